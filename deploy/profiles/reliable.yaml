# Reliable hot path without deadlines: the raw floor loop's QoS (tools/launcher/README.md).
name: reliable
layout: per-joint
hot_qos: reliable-no-deadline
command_qos: reliable-no-deadline
