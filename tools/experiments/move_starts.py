#!/usr/bin/env python3
# Writes a copy of a map set with every map's start moved to a seeded random free cell reachable from the
# original start and at least 15 cells (Chebyshev) from it (docs/RESULTS.md, "Planner presets per map": the
# same buildings from other starts). The file format is docs/DATA.md "Map-set file".
#
#   python3 tools/experiments/move_starts.py IN.mapset OUT.mapset SEED
import struct, zlib, random, sys
def fail(message):
    sys.exit(f"move_starts.py: {message}")

if len(sys.argv) != 4 or not sys.argv[3].isdigit():
    fail("usage: move_starts.py IN.mapset OUT.mapset SEED (SEED a non-negative integer)")
src, dst, seed = sys.argv[1], sys.argv[2], int(sys.argv[3])
try:
    data = open(src, 'rb').read()
except OSError as e:
    fail(f"{src}: {e.strerror}")
if len(data) < 32 or data[:8] != b'SVYMAPS\0':
    fail(f"{src}: not a map-set file (no SVYMAPS header)")
magic, ver, crc, plen, clen = struct.unpack('<8sIIQQ', data[:32])
if ver != 1:
    fail(f"{src}: map-set version {ver}, this script reads 1")
try:
    p = zlib.decompress(data[32:])
except zlib.error as e:
    fail(f"{src}: corrupt zlib stream ({e})")
if zlib.crc32(p) != crc or len(p) != plen:
    fail(f"{src}: payload CRC or length mismatch (truncated or corrupt)")
o = 0
def rd(fmt):
    global o
    try:
        v = struct.unpack_from('<' + fmt, p, o)
    except struct.error:
        fail(f"{src}: data ends early at byte {o} of the payload")
    o += struct.calcsize('<' + fmt)
    return v
out = bytearray()
(n,) = rd('H'); kind = p[o:o+n]; o += n
(s,) = rd('Q'); (n,) = rd('I'); source = p[o:o+n]; o += n
(count,) = rd('I')
out += struct.pack('<H', len(kind)) + kind + struct.pack('<Q', s) + struct.pack('<I', len(source)) + source + struct.pack('<I', count)
rng = random.Random(seed)
for m in range(count):
    (n,) = rd('H'); name = p[o:o+n]; o += n
    w, h, sx, sy = rd('HHHH')
    nb = (w * h + 7) // 8
    obst = p[o:o+nb]; o += nb
    bld = p[o:o+nb]; o += nb
    bit = lambda b, i: (b[i // 8] >> (i % 8)) & 1
    free = [i for i in range(w * h) if bit(bld, i) and not bit(obst, i)]
    # reachability: flood from the original start over free cells (8 moves, no corner cutting)
    def ok(x, y): return 0 <= x < w and 0 <= y < h and (y * w + x) in fs
    fs = set(free); seen = {sy * w + sx}; st = [(sx, sy)]
    while st:
        x, y = st.pop()
        for dx in (-1, 0, 1):
            for dy in (-1, 0, 1):
                if (dx or dy) and ok(x + dx, y + dy) and (dx == 0 or dy == 0 or (ok(x + dx, y) and ok(x, y + dy))):
                    c = (y + dy) * w + x + dx
                    if c not in seen: seen.add(c); st.append((x + dx, y + dy))
    far = [c for c in seen if max(abs(c % w - sx), abs(c // w - sy)) >= 15] or list(seen)
    c = rng.choice(sorted(far))
    out += struct.pack('<H', len(name)) + name + struct.pack('<HHHH', w, h, c % w, c // w) + obst + bld
if o != len(p):
    fail(f"{src}: {len(p) - o} bytes after the last map")
pay = bytes(out); comp = zlib.compress(pay, 6)
try:
    open(dst, 'wb').write(struct.pack('<8sIIQQ', magic, ver, zlib.crc32(pay), len(pay), len(comp)) + comp)
except OSError as e:
    fail(f"{dst}: {e.strerror}")
