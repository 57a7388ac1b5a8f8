# A site inventory (services/site/README.md, docs/NETWORK.md "Many machines: the inventory"):
# the machines of one platoon-fdi deployment and what each runs. On each machine:
#   deploy/run.sh --site deploy/sites/example_lan.yaml --host NAME [--epoch UNIX_MS]
# (the hosts' clocks synchronised, e.g. NTP). All hosts in the lab: ... --site FILE --lab.
# Here: one LAN that passes multicast (SPDP on 239.255.0.1), the roadside unit runs the monitor
# and the console, each vehicle's computer its agent. Check it: build/bin/fdi_site check FILE.
site: example-lan
discovery:
  mode: multicast          # multicast | unicast (initial peers: every host) | server
run:
  scenario: ../scenarios/paper_c.yaml   # relative to this file
  time_scale: 1            # simulated seconds per wall-clock second, the same on every host
  domain: 0                # DDS domain: UDP ports 7400 + 250·domain + ...
  # epoch_unix_ms: 1767225600000   # tick 0 on every host (or run.sh --epoch); clocks in sync
hosts:
  - name: rsu
    address: 192.168.10.2
    roles: [monitor, console]
  - name: car0
    address: 192.168.10.10
    roles: [{agent: 0}]
  - name: car1
    address: 192.168.10.11
    roles: [{agent: 1}]
  - name: car2
    address: 192.168.10.12
    roles: [{agent: 2}]
