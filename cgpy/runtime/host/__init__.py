"""What a host program does around the shaders: parameters, state matrices, scenes, animation,
and the scene renderer both runners share (``renderer``)."""
