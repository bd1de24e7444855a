"""pronk-hil's parts: the scenario model, the runner, metrics, criteria and plots."""
