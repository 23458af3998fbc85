"""The job options come from one source, the proto's JobOptions: the Python keywords and CLI
flags are its fields (plus the documented aliases), a spec sets exactly the options given,
wrong types are refused naming the option, and `remesh-client options --json` (the C++ table)
names the same options with the same types, its ranges enforced by the server."""
import json
import os
import subprocess
import tempfile
import unittest

import grpc
import numpy as np

import support
import remesh_client
from remesh_client import RemeshError, options
from remesh_client.__main__ import parser
from remesh_client.client import Client
from remesh_client.remesh.v1 import remesh_pb2

FIELDS = {f.name: f for f in remesh_pb2.JobOptions.DESCRIPTOR.fields}
DOCUMENTED_ALIASES = {"optimize": "optimize_iterations", "feature_angle": "feature_angle_deg",
                      "evolve": "evolve_time", "dt": "evolve_dt"}


def spec(**kw):
    return Client._spec(input_format="ply", output_format=None, total=1, **kw)


def sample(opt):
    """A value of the option that is not the field's default."""
    if opt.kind == "bool":
        return True
    if opt.kind == "int":
        return 3
    if opt.kind == "real":
        return 0.5
    if opt.kind == "text":
        return "sphere:r=1"
    if opt.kind == "choice":
        return next(name for name, number in opt.choices.items() if number != 0)
    return [(0, 1), (1, 2)]


def wrong(opt):
    """A value of the wrong type for the option."""
    return {"bool": "yes", "int": 1.5, "real": "x", "text": 5, "choice": 5,
            "pairs": "0 1"}[opt.kind]


def just_below(entry):
    """A value just below the option's min (never a 0 that the option takes as a default)."""
    lo = entry["min"]
    value = int(lo) - 1 if entry["type"] == "int" else lo - max(abs(lo) * 1e-3, 1e-6)
    if value == 0 and entry.get("zero_means"):
        value = -1
    return value


def cli_flags():
    """{option name: its flags} of python -m remesh_client."""
    return {a.dest: list(a.option_strings) for a in parser()._actions
            if a.dest in options.OPTIONS}


def client_binary():
    return os.path.join(os.path.dirname(support.server_binary()), "remesh-client")


def options_json():
    """The C++ CLI's option table, or None when the binary has no `options` command."""
    path = client_binary()
    if not os.access(path, os.X_OK):
        return None
    r = subprocess.run([path, "options", "--json"], capture_output=True, text=True, timeout=30)
    if r.returncode != 0:
        return None
    try:
        table = json.loads(r.stdout)
    except ValueError:
        return None
    return table if isinstance(table, list) else None


class Keywords(unittest.TestCase):
    def test_keywords_are_the_proto_fields_and_the_aliases(self):
        self.assertEqual(list(options.OPTIONS), list(FIELDS))  # the proto's order too
        self.assertEqual(options.ALIASES, DOCUMENTED_ALIASES)
        self.assertEqual(options.KEYWORDS, set(FIELDS) | set(DOCUMENTED_ALIASES))
        for name in FIELDS:
            self.assertEqual(options.canonical(name), name)
        for alias, name in DOCUMENTED_ALIASES.items():
            self.assertEqual(options.canonical(alias), name)

    def test_no_option_is_shadowed_by_a_call_keyword(self):
        import inspect
        for fn in (Client.remesh, Client.remesh_many, Client._spec):
            named = {p.name for p in inspect.signature(fn).parameters.values()
                     if p.kind != p.VAR_KEYWORD}
            self.assertFalse(named & options.KEYWORDS, fn.__name__)

    def test_every_keyword_is_accepted_by_remesh(self):
        for keyword in sorted(options.KEYWORDS):
            opt = options.OPTIONS[options.canonical(keyword)]
            with self.subTest(keyword=keyword):
                s = spec(**{keyword: sample(opt)})
                self.assertTrue(s.options.ListFields())

    def test_unknown_keyword_is_refused_naming_it_and_the_valid_ones(self):
        with self.assertRaises(RemeshError) as cm:
            spec(optimise=3)
        e = cm.exception
        self.assertEqual(e.code, grpc.StatusCode.INVALID_ARGUMENT)
        self.assertIn("'optimise'", e.message)
        for name in list(FIELDS) + list(DOCUMENTED_ALIASES):
            self.assertIn(name, e.message)
        with self.assertRaises(RemeshError):
            spec(optimise=None)  # unknown even when None

    def test_an_option_given_twice_is_refused(self):
        with self.assertRaises(RemeshError) as cm:
            spec(optimize=1, optimize_iterations=2)
        self.assertIn("optimize_iterations", cm.exception.message)

    def test_cli_flags_are_the_fields_with_dashes_and_the_aliases(self):
        ap = parser()
        flags = cli_flags()
        self.assertEqual(list(flags), list(FIELDS))
        for name in FIELDS:
            self.assertEqual(flags[name][0], "--" + name.replace("_", "-"))
        for alias, name in DOCUMENTED_ALIASES.items():
            self.assertIn("--" + alias.replace("_", "-"), flags[name])
        a = ap.parse_args(["in.obj", "out.ply"])
        self.assertEqual(options.from_namespace(a), {})
        with tempfile.TemporaryDirectory() as tmp:
            pairs = os.path.join(tmp, "features.txt")  # remesh-client's format
            with open(pairs, "w") as fh:
                fh.write("# crease\n0 1\n\n2 3  # end\n")
            a = ap.parse_args(["in.obj", "out.ply", "--optimize", "3", "--feature-angle", "30",
                               "--evolve", "0.1", "--dt", "0.01", "--degree", "0", "--adapt",
                               "--repair", "off", "--feature-edges", pairs,
                               "--min-edge", "0.2", "--gradation", "1.2"])
        self.assertEqual(options.from_namespace(a), dict(
            optimize_iterations=3, feature_angle_deg=30.0, evolve_time=0.1, evolve_dt=0.01,
            degree=0, adapt=True, repair="off", feature_edges=[(0, 1), (2, 3)], min_edge=0.2,
            gradation=1.2))
        o = spec(**options.from_namespace(a)).options
        self.assertTrue(o.HasField("degree"))
        self.assertEqual(list(o.feature_edges), [0, 1, 2, 3])


class Spec(unittest.TestCase):
    def test_no_options_set_no_fields(self):
        s = spec()
        self.assertEqual(s.options.ListFields(), [])
        self.assertEqual(s.output_format, remesh_pb2.MESH_FORMAT_PLY)
        self.assertEqual(spec(degree=None, refine=None).options.ListFields(), [])

    def test_each_option_sets_exactly_its_field(self):
        for name, opt in options.OPTIONS.items():
            with self.subTest(option=name):
                fields = [f.name for f, _ in spec(**{name: sample(opt)}).options.ListFields()]
                self.assertEqual(fields, [name])

    def test_optional_fields_are_sent_as_an_explicit_zero(self):  # (or False)
        optional = [f.name for f in FIELDS.values()
                    if f.containing_oneof is not None and f.containing_oneof.name == "_" + f.name]
        self.assertTrue({"degree", "adapt_every", "gradation", "feature_angle_deg"}
                        <= set(optional), optional)
        for name in optional:
            with self.subTest(option=name):
                zero = False if options.OPTIONS[name].kind == "bool" else 0
                o = spec(**{name: zero}).options
                self.assertTrue(o.HasField(name))
                self.assertEqual(getattr(o, name), zero)

    def test_values_by_type(self):
        o = spec(projection="WALTON", repair=False, surface="iteration", refine="cubic",
                 feature_edges=np.array([[0, 1], [5, 6]], dtype=np.int32),
                 optimize=np.int64(4), target_edge_rel=np.float32(0.5), untangle=np.bool_(True)
                 ).options
        self.assertEqual(o.projection, remesh_pb2.PROJECTION_WALTON)
        self.assertEqual(o.repair, remesh_pb2.REPAIR_MODE_OFF)
        self.assertEqual(o.surface, remesh_pb2.REFERENCE_SURFACE_ITERATION)
        self.assertEqual(o.refine, remesh_pb2.REFINE_ORDER_CUBIC)
        self.assertEqual(list(o.feature_edges), [0, 1, 5, 6])
        self.assertEqual(o.optimize_iterations, 4)
        self.assertTrue(o.untangle)
        self.assertEqual(spec(repair=True).options.repair, remesh_pb2.REPAIR_MODE_ON)
        self.assertEqual(spec(refine="cubic").output_format, remesh_pb2.MESH_FORMAT_GMSH)
        self.assertEqual(spec(feature_edges=[]).options.ListFields(), [])

    def test_enum_names_drop_the_prefix_and_unspecified(self):
        self.assertEqual(list(options.OPTIONS["projection"].choices),
                         ["walf", "linear", "walton", "none"])
        self.assertEqual(list(options.OPTIONS["refine"].choices), ["none", "quadratic", "cubic"])
        self.assertEqual(list(options.OPTIONS["repair"].choices), ["on", "off"])
        for bad in ("unspecified", "PROJECTION_WALF", "walf2"):
            with self.assertRaises(RemeshError) as cm:
                spec(projection=bad)
            self.assertIn("projection", cm.exception.message)

    def test_wrong_types_are_refused_naming_the_option(self):
        for keyword in sorted(options.KEYWORDS):
            opt = options.OPTIONS[options.canonical(keyword)]
            for value in (wrong(opt), [1, 2, 3] if opt.kind == "pairs" else True
                          if opt.kind in ("int", "real") else None):
                if value is None:
                    continue
                with self.subTest(keyword=keyword, value=value):
                    with self.assertRaises(RemeshError) as cm:
                        spec(**{keyword: value})
                    self.assertEqual(cm.exception.code, grpc.StatusCode.INVALID_ARGUMENT)
                    self.assertIn(opt.name, cm.exception.message)

    def test_no_range_checks_in_python(self):
        o = spec(degree=0, optimize=-1, gradation=0.5, target_edge_rel=1e9).options
        self.assertEqual((o.degree, o.optimize_iterations, o.gradation), (0, -1, 0.5))


class CliTable(unittest.TestCase):
    """`remesh-client options --json`: the C++ CLI's table of the same options."""

    @classmethod
    def setUpClass(cls):
        cls.table = options_json()
        if cls.table is None:
            raise unittest.SkipTest(f"{client_binary()} has no `options --json` command")
        cls.server = support.Server("--workers", "2").start()

    @classmethod
    def tearDownClass(cls):
        cls.server.stop()

    def test_names_are_python_keywords_and_proto_fields(self):
        names = [e["name"] for e in self.table]
        for name in names:
            self.assertIn(name, options.KEYWORDS)
            self.assertIn(name, FIELDS)
        self.assertEqual(sorted(names), sorted(FIELDS))
        py_flags = cli_flags()
        for e in self.table:
            opt = options.OPTIONS[e["name"]]
            with self.subTest(option=e["name"]):
                self.assertEqual(e["type"], opt.kind)
                self.assertIn("--" + e["name"].replace("_", "-"), e["flags"])
                self.assertEqual(sorted(e["flags"]), sorted(py_flags[e["name"]]))
                if opt.kind == "choice":
                    self.assertEqual(list(e["choices"]), list(opt.choices))

    def test_just_below_the_min_is_refused_by_the_server(self):
        v, f = support.icosphere(1)
        checked = 0
        with remesh_client.Client(self.server.address, retries=0, timeout=60) as c:
            for e in self.table:
                if e["type"] not in ("int", "real") or e.get("min") is None:
                    continue
                value = just_below(e)
                with self.subTest(option=e["name"], value=value):
                    with self.assertRaises(RemeshError) as cm:
                        c.remesh(v, f, **{e["name"]: value})
                    self.assertEqual(cm.exception.code, grpc.StatusCode.INVALID_ARGUMENT,
                                     str(cm.exception))
                    self.assertIn(e["name"], cm.exception.message)
                checked += 1
        self.assertGreater(checked, 0)


if __name__ == "__main__":
    unittest.main()
