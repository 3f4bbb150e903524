"""Tools on top of the graph: the `sil` command, runner, recorder, replay (incl. the flight-software
re-run), report, campaign, benches and the thesis validation. Imports anything below it; nothing
imports it but tests."""
