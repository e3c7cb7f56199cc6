"""Benchmarks: the model against JSBSim, the linear tools, the nodes on the middleware."""
