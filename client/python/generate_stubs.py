#!/usr/bin/env python3
"""Regenerates the checked-in gRPC stubs of remesh_client from proto/remesh/v1/remesh.proto.

    client/python/generate_stubs.py            # rewrite remesh_client/remesh/v1/*.py, *.pyi
    client/python/generate_stubs.py --check    # regenerate into a temp dir, diff, exit 1 if stale

The stubs are checked in so that installing the package needs only grpcio and protobuf at run
time, not a code generator. They are made with Debian 12's `protoc` (libprotoc 3.21.12, the
same release as its python3-protobuf runtime) and `grpc_python_plugin` (grpc 1.51, the same as
python3-grpcio), both from the packages the C++ build already needs (protobuf-compiler,
protobuf-compiler-grpc). grpc_tools' bundled protoc on Debian 12 (3.5) predates proto3
`optional`, which remesh.proto uses (EvolveMetrics.radius_err): dropping the label would lose
that field's presence in the generated class. One fix-up follows protoc: the absolute import
`from remesh.v1 import remesh_pb2` of the service module becomes relative, so the stubs live
inside this package (remesh_client.remesh.v1) and claim no top-level `remesh` package.

Type stubs: protoc's `--pyi_out` writes remesh_pb2.pyi; remesh_pb2_grpc.pyi (the plugin of
grpc 1.51 writes none) is written here from the service descriptor. remesh_docs.py holds the
proto's comments of every message field (``FIELD_COMMENTS["JobOptions.degree"]``), read from
protoc's descriptor set with source info: the client's help texts of the job options.

Exit status: 0 ok (or fresh), 1 stale / generator error, 77 protoc or the plugin is missing or
is another version than the one that made the checked-in stubs (nothing to compare against).
"""
import argparse
import difflib
import os
import re
import shutil
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
DEFAULT_PROTO_ROOT = os.path.normpath(os.path.join(HERE, "..", "..", "proto"))
DEFAULT_PACKAGE = os.path.join(HERE, "remesh_client")
PROTO = "remesh/v1/remesh.proto"
# The generated files, relative to the package directory.
FILES = ("remesh/v1/__init__.py", "remesh/v1/remesh_pb2.py", "remesh/v1/remesh_pb2_grpc.py",
         "remesh/v1/remesh_pb2.pyi", "remesh/v1/remesh_pb2_grpc.pyi", "remesh/v1/remesh_docs.py")
GENERATED_BY_PROTOC = ("remesh/v1/remesh_pb2.py", "remesh/v1/remesh_pb2_grpc.py",
                       "remesh/v1/remesh_pb2.pyi")
INIT_TEMPLATE = '''"""Generated gRPC stubs of remesh.v1 (proto/remesh/v1/remesh.proto). DO NOT EDIT.

Regenerate with client/python/generate_stubs.py; generator: {version} + grpc_python_plugin.
"""
'''


class GeneratorMissing(Exception):
    pass


def tools():
    """(protoc path, plugin path, protoc version line); GeneratorMissing if either is absent."""
    protoc = os.environ.get("PROTOC") or shutil.which("protoc")
    plugin = os.environ.get("GRPC_PYTHON_PLUGIN") or shutil.which("grpc_python_plugin")
    if not protoc or not plugin:
        raise GeneratorMissing("needs protoc and grpc_python_plugin on PATH "
                               "(Debian: protobuf-compiler protobuf-compiler-grpc)")
    r = subprocess.run([protoc, "--version"], capture_output=True, text=True)
    if r.returncode != 0:
        raise GeneratorMissing(f"{protoc} --version failed: {r.stderr.strip()}")
    return protoc, plugin, r.stdout.strip()


def checked_in_version(package_dir):
    """The generator version recorded in the checked-in remesh/v1/__init__.py, or None."""
    try:
        with open(os.path.join(package_dir, FILES[0]), encoding="utf-8") as f:
            m = re.search(r"generator: (.*) \+ grpc_python_plugin", f.read())
    except OSError:
        return None
    return m.group(1) if m else None


def _file_descriptor(data):
    """The FileDescriptorProto of PROTO in a serialized FileDescriptorSet."""
    from google.protobuf import descriptor_pb2
    fds = descriptor_pb2.FileDescriptorSet.FromString(data)
    for f in fds.file:
        if f.name == PROTO:
            return f
    raise RuntimeError(f"protoc's descriptor set has no {PROTO}")


def _comment(loc):
    text = (loc.leading_comments or loc.trailing_comments).strip() if loc else ""
    return " ".join(line.strip() for line in text.splitlines() if line.strip())


def docs_module(file_proto):
    """remesh_docs.py: FIELD_COMMENTS, "Message.field" -> the field's comment in the proto
    ('' when it has none), for every field of every top-level message."""
    locations = {tuple(loc.path): loc for loc in file_proto.source_code_info.location}
    lines = [f'"""The comments of the fields of {PROTO}, from protoc\'s source info. DO NOT EDIT.',
             "",
             "Regenerate with client/python/generate_stubs.py.",
             '"""',
             "from typing import Dict",
             "",
             "FIELD_COMMENTS: Dict[str, str] = {"]
    for mi, msg in enumerate(file_proto.message_type):
        for fi, field in enumerate(msg.field):
            # FileDescriptorProto.message_type = 4, DescriptorProto.field = 2
            text = _comment(locations.get((4, mi, 2, fi)))
            lines.append(f"    {msg.name + '.' + field.name!r}: {text!r},")
    lines.append("}")
    return "\n".join(lines) + "\n"


_CALLABLES = {(False, False): "UnaryUnaryMultiCallable", (False, True): "UnaryStreamMultiCallable",
              (True, False): "StreamUnaryMultiCallable", (True, True): "StreamStreamMultiCallable"}


def grpc_pyi(file_proto):
    """remesh_pb2_grpc.pyi: the stub, servicer and registration function of each service."""
    def py_type(full_name):
        return "_pb2." + full_name.rsplit(".", 1)[-1]

    out = ['"""Type stubs of remesh_pb2_grpc.py (written by generate_stubs.py). DO NOT EDIT."""',
           "from typing import Any, Iterator",
           "",
           "import grpc",
           "",
           "from . import remesh_pb2 as _pb2",
           ""]
    for svc in file_proto.service:
        out += ["", f"class {svc.name}Stub:",
                "    def __init__(self, channel: grpc.Channel) -> None: ..."]
        for m in svc.method:
            kind = _CALLABLES[(m.client_streaming, m.server_streaming)]
            out.append(f"    {m.name}: grpc.{kind}")
        out += ["", "", f"class {svc.name}Servicer:"]
        for m in svc.method:
            req = py_type(m.input_type)
            req = f"Iterator[{req}]" if m.client_streaming else req
            resp = py_type(m.output_type)
            resp = f"Iterator[{resp}]" if m.server_streaming else resp
            out.append(f"    def {m.name}(self, request: {req}, "
                       f"context: grpc.ServicerContext) -> {resp}: ...")
        out += ["", "", f"def add_{svc.name}Servicer_to_server(servicer: {svc.name}Servicer, "
                        "server: grpc.Server) -> None: ..."]
        out += ["", "", f"class {svc.name}:"]
        for m in svc.method:
            out += ["    @staticmethod",
                    f"    def {m.name}(*args: Any, **kwargs: Any) -> Any: ..."]
    return "\n".join(out) + "\n"


def generate(proto_root, package_dir):
    """Writes the FILES under package_dir (created as needed) from proto_root/PROTO."""
    protoc, plugin, version = tools()
    with tempfile.TemporaryDirectory(prefix="remesh-stubs-") as tmp:
        descriptor_set = os.path.join(tmp, "remesh.desc")
        r = subprocess.run([protoc, "-I" + proto_root, "--python_out=" + tmp, "--pyi_out=" + tmp,
                            "--grpc_out=" + tmp, "--plugin=protoc-gen-grpc=" + plugin,
                            "--include_source_info", "--descriptor_set_out=" + descriptor_set,
                            PROTO],
                           capture_output=True, text=True)
        if r.returncode != 0:
            raise RuntimeError(f"protoc failed on {PROTO}: {r.stderr.strip()}")
        out = {}
        for name in GENERATED_BY_PROTOC:
            with open(os.path.join(tmp, name), encoding="utf-8") as f:
                out[name] = f.read()
        with open(descriptor_set, "rb") as f:
            file_proto = _file_descriptor(f.read())
    out["remesh/v1/remesh_pb2_grpc.pyi"] = grpc_pyi(file_proto)
    out["remesh/v1/remesh_docs.py"] = docs_module(file_proto)
    grpc_mod = FILES[2]
    fixed, n = re.subn(r"^from remesh\.v1 import remesh_pb2 as ",
                       "from . import remesh_pb2 as ", out[grpc_mod], flags=re.M)
    if n != 1:
        raise RuntimeError(f"{grpc_mod}: expected one 'from remesh.v1 import remesh_pb2' line")
    out[grpc_mod] = fixed
    out[FILES[0]] = INIT_TEMPLATE.format(version=version)
    for name, text in out.items():
        path = os.path.join(package_dir, name)
        os.makedirs(os.path.dirname(path), exist_ok=True)
        with open(path, "w", encoding="utf-8", newline="\n") as f:
            f.write(text)
    return version


def check(proto_root, package_dir):
    """Regenerates into a temp dir and compares with package_dir; returns the exit status."""
    try:
        _, _, version = tools()
    except GeneratorMissing as e:
        print(f"generate_stubs: skip: {e}", file=sys.stderr)
        return 77
    recorded = checked_in_version(package_dir)
    if recorded != version:
        print(f"generate_stubs: skip: the checked-in stubs were made by {recorded!r}, this "
              f"machine has {version!r}: their texts are not comparable", file=sys.stderr)
        return 77
    with tempfile.TemporaryDirectory(prefix="remesh-stubs-check-") as tmp:
        generate(proto_root, tmp)
        stale = []
        for name in FILES:
            with open(os.path.join(tmp, name), encoding="utf-8") as f:
                want = f.read()
            try:
                with open(os.path.join(package_dir, name), encoding="utf-8") as f:
                    have = f.read()
            except OSError:
                have = ""
            if want != have:
                stale.append(name)
                diff = difflib.unified_diff(have.splitlines(), want.splitlines(),
                                            "checked-in/" + name, "regenerated/" + name,
                                            lineterm="", n=1)
                print("\n".join(list(diff)[:40]), file=sys.stderr)
    if stale:
        print(f"generate_stubs: STALE: {', '.join(stale)} differ from what {PROTO} generates; "
              f"run client/python/generate_stubs.py and check the result in", file=sys.stderr)
        return 1
    print(f"generate_stubs: the checked-in stubs match {PROTO} ({version})")
    return 0


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--proto-root", default=DEFAULT_PROTO_ROOT,
                    help="folder that holds remesh/v1/remesh.proto")
    ap.add_argument("--package", default=DEFAULT_PACKAGE,
                    help="the remesh_client package folder (stubs go to remesh/v1 under it)")
    ap.add_argument("--check", action="store_true",
                    help="compare instead of writing; exit 1 when the stubs are stale")
    a = ap.parse_args()
    if a.check:
        return check(a.proto_root, a.package)
    try:
        version = generate(a.proto_root, a.package)
    except GeneratorMissing as e:
        print(f"generate_stubs: {e}", file=sys.stderr)
        return 77
    print(f"generate_stubs: wrote {', '.join(FILES)} under {a.package} ({version})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
