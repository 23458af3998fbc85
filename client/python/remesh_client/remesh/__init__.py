"""Generated protocol packages (remesh.v1); see client/python/generate_stubs.py."""
