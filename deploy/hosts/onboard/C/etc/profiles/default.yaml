# The services' defaults: per-joint hot-path topics, best-effort without a deadline
# (common/service/README.md, transport profile).
name: default
layout: per-joint
hot_qos: no-deadline
command_qos: no-deadline
view_rate_hz: 50   # live views' copies of the loop-rate streams (<topic>/view), Hz; 0: none
