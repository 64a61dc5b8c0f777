#!/usr/bin/env python3
# Writes a copy of a map set with every map's start moved to a seeded random free cell reachable from the
# original start and at least 15 cells (Chebyshev) from it (docs/RESULTS.md, "Planner presets per map": the
# same buildings from other starts). The file format is docs/DATA.md "Map-set file".
#
#   python3 tools/experiments/move_starts.py IN.mapset OUT.mapset SEED
import struct, zlib, random, sys
src, dst, seed = sys.argv[1], sys.argv[2], int(sys.argv[3])
data = open(src, 'rb').read()
magic, ver, crc, plen, clen = struct.unpack('<8sIIQQ', data[:32])
p = zlib.decompress(data[32:])
assert zlib.crc32(p) == crc
o = 0
def rd(fmt):
    global o
    v = struct.unpack_from('<' + fmt, p, o); o += struct.calcsize('<' + fmt); return v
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
assert o == len(p)
pay = bytes(out); comp = zlib.compress(pay, 6)
open(dst, 'wb').write(struct.pack('<8sIIQQ', magic, ver, zlib.crc32(pay), len(pay), len(comp)) + comp)
