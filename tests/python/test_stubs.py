"""The checked-in stubs (client/python/remesh_client/remesh/v1) are what the proto generates.

Installing the package must not need a code generator, so the stubs are checked in; this test
regenerates them from proto/remesh/v1/remesh.proto into a temporary folder with the same
generator (client/python/generate_stubs.py) and fails when they differ: rerun the script after
changing the proto. Skipped where protoc or grpc_python_plugin is missing or another version.
"""
import importlib.util
import os
import unittest

import support

spec = importlib.util.spec_from_file_location(
    "generate_stubs", os.path.join(support.PACKAGE_ROOT, "generate_stubs.py"))
generate_stubs = importlib.util.module_from_spec(spec)
spec.loader.exec_module(generate_stubs)


class Stubs(unittest.TestCase):
    def test_checked_in_stubs_are_fresh(self):
        try:
            generate_stubs.tools()
        except generate_stubs.GeneratorMissing as e:
            self.skipTest(str(e))
        rc = generate_stubs.check(generate_stubs.DEFAULT_PROTO_ROOT,
                                  generate_stubs.DEFAULT_PACKAGE)
        if rc == 77:
            self.skipTest("another protoc version than the one that made the stubs")
        self.assertEqual(rc, 0, "the checked-in stubs are stale: run "
                                "client/python/generate_stubs.py (diff on stderr)")

    def test_check_detects_a_stale_stub(self):
        try:
            generate_stubs.tools()
        except generate_stubs.GeneratorMissing as e:
            self.skipTest(str(e))
        import shutil
        import tempfile
        with tempfile.TemporaryDirectory() as tmp:
            pkg = os.path.join(tmp, "remesh_client")
            shutil.copytree(generate_stubs.DEFAULT_PACKAGE, pkg)
            path = os.path.join(pkg, "remesh", "v1", "remesh_pb2.py")
            with open(path, "a") as fh:
                fh.write("# edited\n")
            if generate_stubs.check(generate_stubs.DEFAULT_PROTO_ROOT, pkg) == 77:
                self.skipTest("another protoc version than the one that made the stubs")
            self.assertEqual(generate_stubs.check(generate_stubs.DEFAULT_PROTO_ROOT, pkg), 1)

    def test_type_stubs_and_field_comments_are_generated(self):
        from remesh_client.remesh.v1 import remesh_docs
        v1 = os.path.join(generate_stubs.DEFAULT_PACKAGE, "remesh", "v1")
        with open(os.path.join(v1, "remesh_pb2.pyi")) as fh:
            self.assertIn("class JobOptions(_message.Message):", fh.read())
        with open(os.path.join(v1, "remesh_pb2_grpc.pyi")) as fh:
            text = fh.read()
        self.assertIn("class RemesherStub:", text)
        self.assertIn("Remesh: grpc.StreamStreamMultiCallable", text)
        self.assertIn("GetServerInfo: grpc.UnaryUnaryMultiCallable", text)
        from remesh_client.remesh.v1 import remesh_pb2
        for f in remesh_pb2.JobOptions.DESCRIPTOR.fields:
            self.assertIn("JobOptions." + f.name, remesh_docs.FIELD_COMMENTS)
        self.assertIn("1..6", remesh_docs.FIELD_COMMENTS["JobOptions.degree"])

    def test_stubs_cover_the_service(self):
        from remesh_client.remesh.v1 import remesh_pb2, remesh_pb2_grpc
        svc = remesh_pb2.DESCRIPTOR.services_by_name["Remesher"]
        self.assertEqual({m.name for m in svc.methods}, {"Remesh", "GetServerInfo"})
        self.assertTrue(hasattr(remesh_pb2_grpc, "RemesherStub"))
        fields = remesh_pb2.JobOptions.DESCRIPTOR.fields_by_name
        self.assertIn("repair", fields)
        self.assertIn("repaired", remesh_pb2.IterationMetrics.DESCRIPTOR.fields_by_name)
        m = remesh_pb2.IterationMetrics()
        self.assertFalse(m.HasField("self_intersections"))  # unset (iteration records) != 0
        m.self_intersections = 0
        self.assertTrue(m.HasField("self_intersections"))
        o = remesh_pb2.JobOptions()
        for name in ("degree", "adapt_every", "gradation", "feature_angle_deg"):
            self.assertFalse(o.HasField(name), name)  # unset = the server's default, != 0
            setattr(o, name, 0)
            self.assertTrue(o.HasField(name), name)
        e = remesh_pb2.EvolveMetrics()
        self.assertFalse(e.HasField("radius_err"))  # proto3 optional kept its presence
        e.radius_err = 0.0
        self.assertTrue(e.HasField("radius_err"))


if __name__ == "__main__":
    unittest.main()
