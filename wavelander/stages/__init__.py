"""One module per CLI stage, each `run(config, ctx)`; imported on use by wavelander.runtime.registry."""
