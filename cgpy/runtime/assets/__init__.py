"""Meshes and images a scene loads."""
