"""What a host program does around the shaders: parameters, state matrices, scenes, animation."""
