"""`python -m sensors_node`: the node process (signals are caught from the first instruction on)."""

from membrane_sil import early_signals

early_signals.install()

from membrane_sil import rosnode  # noqa: E402  (after the handlers)
from sensors_node.node import main  # noqa: E402

rosnode.process_main("sensors_node", main)
