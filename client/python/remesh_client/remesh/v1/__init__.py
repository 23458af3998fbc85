"""Generated gRPC stubs of remesh.v1 (proto/remesh/v1/remesh.proto). DO NOT EDIT.

Regenerate with client/python/generate_stubs.py; generator: libprotoc 3.21.12 + grpc_python_plugin.
"""
