%YAML:1.0
# The default fault campaign of `rsms campaign` (issue 7 item 6): every fault the issue names, one after the
# other with quiet time between them, so that each one's effects are its own. The plan repeats every period_s:
# a longer --duration runs it again and again (the long soak). Keys: simulation/docs/faults.md.
# No fault is `optional`: this is the qualification campaign (the certification package runs it), and a fault
# of it that was not injected fails it. The network partition needs root (its lab of network namespaces); CI
# runs as root and injects it. Run as another user, the campaign says NOT INJECTED for the partition, complete:
# false, and FAILED, which is the truth: the partition was not qualified. Marking it optional would let a
# campaign without it pass silently (a plan of your own can say `optional: true` to try the rest as a user).
period_s: 75
faults:
  - name: left camera stalled
    kind: camera_stall
    camera: left
    start_s: 3
    duration_s: 1
  - name: right camera unplugged
    kind: camera_unplug
    camera: right
    start_s: 6
    duration_s: 1.5
  - name: left link corrupted
    kind: byte_corruption
    camera: left
    start_s: 10
    duration_s: 2
    rate: 0.002
  - name: right frames dropped
    kind: frame_drops
    camera: right
    start_s: 14
    duration_s: 2
    rate: 0.2
  - name: sun upper
    kind: sun
    position: upper
    start_s: 18
    duration_s: 3
  - name: sun middle
    kind: sun
    position: middle
    start_s: 23
    duration_s: 3
  - name: sun lower
    kind: sun
    position: lower
    start_s: 28
    duration_s: 3
  - name: spurious blobs
    kind: spurious_blobs
    start_s: 33
    duration_s: 2
    rate: 0.5
  - name: missing disks
    kind: missing_disk
    start_s: 37
    duration_s: 2
    rate: 0.5
  - name: "rpm step to 150 percent"
    kind: rpm_step
    start_s: 41
    duration_s: 3
    rpm_percent: 150
  - name: "rpm step to 50 percent"
    kind: rpm_step
    start_s: 46
    duration_s: 3
    rpm_percent: 50
  - name: "rpm ramp to 50 percent"
    kind: rpm_ramp
    start_s: 51
    duration_s: 4
    rpm_percent: 50
  - name: "rpm ramp to 150 percent"
    kind: rpm_ramp
    start_s: 57
    duration_s: 4
    rpm_percent: 150
  - name: "1-per-rev pulses lost"
    kind: lost_pulses
    start_s: 63
    duration_s: 1
  - name: "estimation killed, backup running"
    kind: estimation_killed
    backup: "yes"
    start_s: 66
    duration_s: 1
  - name: "estimation killed, no backup"
    kind: estimation_killed
    backup: "no"
    start_s: 67.5
    duration_s: 1
  # After the restarts of the kills have settled (the processes' discovery): the partition's effects are its own.
  - name: network partition
    kind: network_partition
    start_s: 71
    duration_s: 1.5
