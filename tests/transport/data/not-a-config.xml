<?xml version="1.0"?>
<!-- Deliberately malformed: the bad-input tests check that both vendors reject it. -->
<dds><profiles><participant profile_name="x">
