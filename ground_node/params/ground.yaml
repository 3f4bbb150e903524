ground_node:
  ros__parameters:
    ack_timeout_s: 20.0       # wall time to wait for the acknowledgement of each uploaded command
    telemetry_period_s: 10.0  # sim s between telemetry records in DIR/ground_telemetry.jsonl
    # Time-tagged command timeline, uploaded before the first step and executed by the ACS at
    # its time (deterministic in lockstep). Entries:
    #   {t: 100.0, mode: MANEUVER, target: {frame: orbit, direction: [0, 0, 1]}}
    #   {t: 0.0, mode: NOMINAL}
    #   {t: 50.0, mode: MANEUVER, target: {frame: ground_point, latitude_deg: 35.2, longitude_deg: 137.0}}
    timeline: []
