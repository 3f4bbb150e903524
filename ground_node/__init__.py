"""ground_node: operator side (validated mode commands, timelines, acknowledgements, telemetry)."""
