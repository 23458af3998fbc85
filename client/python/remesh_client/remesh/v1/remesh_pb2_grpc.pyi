"""Type stubs of remesh_pb2_grpc.py (written by generate_stubs.py). DO NOT EDIT."""
from typing import Any, Iterator

import grpc

from . import remesh_pb2 as _pb2


class RemesherStub:
    def __init__(self, channel: grpc.Channel) -> None: ...
    Remesh: grpc.StreamStreamMultiCallable
    GetServerInfo: grpc.UnaryUnaryMultiCallable


class RemesherServicer:
    def Remesh(self, request: Iterator[_pb2.RemeshRequest], context: grpc.ServicerContext) -> Iterator[_pb2.RemeshEvent]: ...
    def GetServerInfo(self, request: _pb2.GetServerInfoRequest, context: grpc.ServicerContext) -> _pb2.ServerInfo: ...


def add_RemesherServicer_to_server(servicer: RemesherServicer, server: grpc.Server) -> None: ...


class Remesher:
    @staticmethod
    def Remesh(*args: Any, **kwargs: Any) -> Any: ...
    @staticmethod
    def GetServerInfo(*args: Any, **kwargs: Any) -> Any: ...
