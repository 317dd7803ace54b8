# Every hot-path endpoint on the catalogue's own "control" profile: best-effort, 3 ms deadline.
name: control
layout: per-joint
hot_qos: control
command_qos: control
view_rate_hz: 50   # live views' copies of the loop-rate streams (<topic>/view), Hz; 0: none
