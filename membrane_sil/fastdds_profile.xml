<?xml version="1.0" encoding="UTF-8" ?>
<!-- Fast DDS defaults for every process of a run (set by membrane_sil/ros_env.py).
     A RELIABLE + KEEP_ALL writer whose slowest reader lags blocks for at most 100 ms by default and then
     fails ("cannot publish data"). Lockstep topics must never lose a sample, so a lagging reader (the
     recorder on a loaded machine) now applies back-pressure: the publisher waits up to 60 s. -->
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <data_writer profile_name="membrane_sil_writer" is_default_profile="true">
    <qos>
      <reliability>
        <max_blocking_time><sec>60</sec></max_blocking_time>
      </reliability>
    </qos>
  </data_writer>
</profiles>
