"""`python -m ground_node`: the node process (signals are caught from the first instruction on)."""

from membrane_sil import early_signals

early_signals.install()

from ground_node.node import main  # noqa: E402
from membrane_sil import rosnode  # noqa: E402  (after the handlers)

rosnode.process_main("ground_node", main)
