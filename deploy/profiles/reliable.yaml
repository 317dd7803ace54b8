# Reliable hot path without deadlines: the raw floor loop's QoS (tools/launcher/README.md).
name: reliable
layout: per-joint
hot_qos: reliable-no-deadline
command_qos: reliable-no-deadline
view_rate_hz: 50   # live views' copies of the loop-rate streams (<topic>/view), Hz; 0: none
