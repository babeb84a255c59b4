<?xml version="1.0" encoding="UTF-8"?>
<!--
  Cyclone DDS configuration: all swarm traffic stays on the loopback interface.

  Use:   export CYCLONEDDS_URI=file://$PWD/deploy/cyclonedds-loopback.xml
  (or ddsperf, or any Cyclone tool, with the same variable).

  swarm::dds::Participant uses the identical text (swarm::dds::LoopbackConfigXml(),
  dds/src/config.cpp) when CYCLONEDDS_URI is unset; when it is set, the variable wins, so
  multi-host or namespace runs point it at their own file. Keep the two copies in step.

  Domain id="any": valid for every domain id (tests use 100-199, one per test).
  NetworkInterface name="lo": discovery and data locators are 127.0.0.1 and the SPDP
  multicast group is joined on lo only; without it Cyclone picks the first non-loopback
  interface (eth0 here) and multicasts on it. multicast="true" because Linux does not flag lo
  as multicast-capable, and Cyclone would otherwise fall back to unicast-only discovery.
  AllowMulticast spdp: multicast for participant discovery only; user data (and the rest of
  discovery) goes unicast to each matched reader. With multicast for data, every participant of
  the domain on this host woke for every data packet of the domain, its own included (27 of 46
  thread wake-ups per tick at N = 4), and the runtime's own DDS round trip took about twice as long:
  docs/benchmarks.md, "Issue 15".
-->
<CycloneDDS><Domain id="any"><General><Interfaces><NetworkInterface name="lo" multicast="true"/></Interfaces><AllowMulticast>spdp</AllowMulticast></General></Domain></CycloneDDS>
