<?xml version="1.0" encoding="UTF-8" ?>
<!-- Faster Fast DDS discovery (measured: first match < 0.5 s); stays loopback-only under
     ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST. Used by the Makefile, the tests and `hydraulic-loading run`. -->
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <participant profile_name="fast_discovery" is_default_profile="true">
    <rtps><builtin><discovery_config>
      <initialAnnouncements><count>10</count><period><nanosec>100000000</nanosec></period></initialAnnouncements>
      <leaseAnnouncement><nanosec>500000000</nanosec></leaseAnnouncement>
      <leaseDuration><sec>5</sec></leaseDuration>
    </discovery_config></builtin></rtps>
  </participant>
</profiles>
