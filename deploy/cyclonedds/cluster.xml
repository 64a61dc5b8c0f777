<?xml version="1.0" encoding="UTF-8"?>
<!--
  Multi-host Cyclone DDS 0.10.2 config for Surveyor: unicast discovery to an explicit peer list, no multicast.

  Every process of one deployment, on every host, uses this file; the host-specific parts come from the
  environment (Cyclone expands ${VAR} in config values):

    export SURVEYOR_DDS_INTERFACE=eth0      # this host's NIC facing the other hosts (see `ip -br addr`)
    export SURVEYOR_DDS_PEER=10.0.0.1       # the learner host's address on that network
    export CYCLONEDDS_URI=file:///opt/surveyor/deploy/cyclonedds/cluster.xml

  The ${VAR:?message} form makes participant creation fail when a variable is unset, instead of silently
  falling back to Cyclone's defaults (first non-loopback interface, multicast discovery).

  Discovery: each participant sends its announcements to the peers listed below (to every participant
  index up to MaxAutoParticipantIndex), and answers whoever contacts it. Actors therefore only need the
  learner's address; the learner finds actors when they announce themselves. Processes on the learner host
  find each other through the same address. Add a <Peer> line for any other host that must be found
  without first contacting it (e.g. a predictor service that clients should see before the learner runs).

  The sizes match loopback.xml (see the measured facts in docs/TRANSPORT.md): large UDP messages and
  fragments, an 8 MB receive buffer, 8 MB of unacknowledged data per writer before it throttles. On a real
  network with an MTU of 1500 the 62000 B fragments are IP-fragmented; that is fine on a LAN, but lower
  FragmentSize to 1400B (and MaxMessageSize to 14720B) across routers that drop IP fragments.
-->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="${SURVEYOR_DDS_INTERFACE:?set SURVEYOR_DDS_INTERFACE to this host's cluster NIC}"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
      <MaxMessageSize>65500B</MaxMessageSize>
      <FragmentSize>62000B</FragmentSize>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>32</MaxAutoParticipantIndex>  <!-- = max DDS processes per host -->
      <Peers>
        <Peer address="${SURVEYOR_DDS_PEER:?set SURVEYOR_DDS_PEER to the learner host address}"/>
        <!-- <Peer address="10.0.0.2"/>  one line per additional host to contact first -->
      </Peers>
    </Discovery>
    <Internal>
      <SocketReceiveBufferSize max="8MB"/>  <!-- soft: what net.core.rmem_max allows; min="..." is a hard error -->
      <SocketSendBufferSize max="2MB"/>
      <Watermarks>
        <WhcHigh>8MB</WhcHigh>
      </Watermarks>
    </Internal>
  </Domain>
</CycloneDDS>
