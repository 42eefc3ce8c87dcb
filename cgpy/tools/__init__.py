"""Tools on top of the runners: comparison metrics, benchmarks."""
