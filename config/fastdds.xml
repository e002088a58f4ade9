<?xml version="1.0" encoding="UTF-8" ?>
<!--
  Fast DDS participant defaults for every pneuservo process (env.sh points FASTRTPS_DEFAULT_PROFILES_FILE
  here). Only discovery timing is changed; transports and locators stay what rmw_fastrtps sets for
  ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST (shared memory + UDP on 127.0.0.1, no multicast).

  Why: Fast DDS announces a new participant 5 times 100 ms apart, then every 3 s. Nodes started
  together (sil starts six) can miss each other's first burst, and then do not meet for up to 3 s.
  Measured before this file: in 3 of 28 real-time SIL runs of 2 s the recorder never discovered the
  controller, so the bag had no valve_command. Announcing 30 times 100 ms apart (3 s), then every
  second, closes that window.
-->
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <participant profile_name="pneuservo_participant" is_default_profile="true">
    <rtps>
      <builtin>
        <discovery_config>
          <initialAnnouncements>
            <count>30</count>
            <period><sec>0</sec><nanosec>100000000</nanosec></period>
          </initialAnnouncements>
          <leaseAnnouncement><sec>1</sec><nanosec>0</nanosec></leaseAnnouncement>
        </discovery_config>
      </builtin>
    </rtps>
  </participant>
</profiles>
