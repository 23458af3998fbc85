#!/usr/bin/env python3
"""Structural checks of the deployment files in docker/ (no cluster, no container engine).

    python3 tests/deploy/check_k8s.py docker
    python3 tests/deploy/check_k8s.py --self-test docker   # the checks catch broken copies

Checks the Kubernetes manifests (docker/k8s/*.yaml), docker/compose.yaml and
docker/Dockerfile against each other: selectors match the pod labels, the native gRPC probes
use the numeric plaintext health port, the ports agree with EXPOSE, resources are set with
requests <= limits, the termination grace (and compose's stop_grace_period) exceeds the job
time limit, the pod runs as the image's non-root user, and so on. A batch Job
(k8s/batch-job.yaml) runs `remesh-client batch` from the Deployment's image against the
headless Service's port, on a declared volume and claim, as the same non-root user, with
resources and restartPolicy OnFailure/Never, and stays out of kustomization.yaml.

Exit 0: all checks passed; 1: a check failed (every failure is listed); 77: PyYAML missing
(ctest reports the test as skipped; install python3-yaml).
"""
import os
import re
import sys

try:
    import yaml
except ImportError:  # pragma: no cover
    print("SKIP: PyYAML not installed (Debian package python3-yaml)")
    sys.exit(77)

SKIP = 77
# remesh-server's --drain-timeout and --shutdown-grace defaults (server/main.cc), seconds.
SERVER_DRAIN_DEFAULT = 10
SERVER_GRACE_DEFAULT = 3
failures = []


def check(cond, msg):
    if not cond:
        failures.append(msg)
    return bool(cond)


def cpu(q):
    """Kubernetes CPU quantity -> cores."""
    q = str(q)
    return float(q[:-1]) / 1000 if q.endswith("m") else float(q)


_MEM = {"Ki": 2**10, "Mi": 2**20, "Gi": 2**30, "Ti": 2**40,
        "k": 1e3, "K": 1e3, "M": 1e6, "G": 1e9, "T": 1e12, "": 1}


def mem(q):
    """Kubernetes/compose memory quantity -> bytes (also compose's 4g / 512m)."""
    m = re.fullmatch(r"([0-9.]+)\s*([KMGT]i|[kKMGT]|[kmgt]b?|)", str(q))
    if not m:
        raise ValueError(f"bad memory quantity {q!r}")
    unit = m.group(2)
    if unit and unit[0] in "kmgt":  # compose: b, k, m, g (binary)
        unit = {"k": "Ki", "m": "Mi", "g": "Gi", "t": "Ti"}[unit[0]]
    return float(m.group(1)) * _MEM[unit]


def duration(d):
    """Compose duration (1m30s, 630s, 10s) -> seconds."""
    total, s = 0.0, str(d)
    for num, unit in re.findall(r"([0-9.]+)(h|ms|m|s|us)", s):
        total += float(num) * {"h": 3600, "m": 60, "s": 1, "ms": 1e-3, "us": 1e-6}[unit]
    if not re.fullmatch(r"(?:[0-9.]+(?:h|ms|m|s|us))+", s):
        raise ValueError(f"bad duration {d!r}")
    return total


def load_all(path):
    with open(path, encoding="utf-8") as f:
        return [d for d in yaml.safe_load_all(f) if d is not None]


def env_map(container):
    out = {}
    for e in container.get("env", []) or []:
        check("name" in e, f"env entry without name: {e}")
        out[e.get("name")] = e.get("value", e.get("valueFrom"))
    return out


def parse_dockerfile(path):
    """The facts of docker/Dockerfile that the manifests must agree with."""
    text = open(path, encoding="utf-8").read()
    # Join continuation lines, drop comments.
    lines, cur = [], ""
    for raw in text.splitlines():
        if raw.lstrip().startswith("#") and not cur:
            continue
        cur += raw.rstrip("\\").rstrip() + " " if raw.endswith("\\") else raw
        if not raw.endswith("\\"):
            lines.append(cur.strip())
            cur = ""
    info = {"expose": set(), "stages": [], "users": {}, "healthcheck": None,
            "stopsignal": None, "entrypoint": None, "args_before_from": set()}
    stage = None
    for line in lines:
        if not line:
            continue
        word, _, rest = line.partition(" ")
        word = word.upper()
        if word == "ARG" and stage is None:
            info["args_before_from"].add(rest.split("=")[0].strip())
        elif word == "FROM":
            parts = rest.split()
            stage = parts[2] if len(parts) >= 3 and parts[1].upper() == "AS" else f"#{len(info['stages'])}"
            info["stages"].append((stage, parts[0]))
        elif word == "EXPOSE":
            info["expose"].update(int(p.split("/")[0]) for p in rest.split())
        elif word == "USER":
            info["users"][stage] = rest.strip()
        elif word == "HEALTHCHECK":
            info["healthcheck"] = rest
        elif word == "STOPSIGNAL":
            info["stopsignal"] = rest.strip()
        elif word == "ENTRYPOINT":
            info["entrypoint"] = rest.strip()
    return info


def check_dockerfile(df):
    check("BASE" in df["args_before_from"], "Dockerfile: ARG BASE must come before the first FROM")
    stages = dict(df["stages"])
    for name in ("build", "runtime-base", "prebuilt", "runtime"):
        check(name in stages, f"Dockerfile: stage {name!r} missing")
    check(stages.get("build") == "${BASE}", "Dockerfile: build stage must be FROM ${BASE}")
    check(stages.get("runtime-base") == "${BASE}", "Dockerfile: runtime-base must be FROM ${BASE}")
    check(df["stages"] and df["stages"][-1][0] == "runtime",
          "Dockerfile: the self-contained 'runtime' stage must be last (the default target)")
    for name in ("prebuilt", "runtime"):
        user = df["users"].get(name, "")
        check(user and not user.startswith("0") and user != "root",
              f"Dockerfile: stage {name} must set a non-root USER (got {user!r})")
    check({50051, 50052} <= df["expose"], f"Dockerfile: EXPOSE 50051 and 50052 (got {df['expose']})")
    check(df["healthcheck"] and "remesh-client health" in df["healthcheck"],
          "Dockerfile: HEALTHCHECK through `remesh-client health`")
    check(df["stopsignal"] == "SIGTERM", "Dockerfile: STOPSIGNAL SIGTERM")
    check(df["entrypoint"] and df["entrypoint"].startswith("["),
          "Dockerfile: ENTRYPOINT in exec form (the server must be PID 1)")


def numeric_uid(user):
    try:
        return int(user.split(":")[0])
    except (ValueError, AttributeError):
        return None


def check_probe(name, probe, health_port):
    if not check(isinstance(probe, dict), f"Deployment: {name} missing"):
        return
    check("grpc" in probe and not ({"httpGet", "tcpSocket", "exec"} & probe.keys()),
          f"Deployment: {name} must be a native grpc probe")
    g = probe.get("grpc", {}) or {}
    check(isinstance(g.get("port"), int), f"Deployment: {name}.grpc.port must be a number (no named ports)")
    check(g.get("port") == health_port,
          f"Deployment: {name}.grpc.port {g.get('port')} is not the plaintext health port {health_port}")
    for k in ("periodSeconds", "failureThreshold"):
        check(isinstance(probe.get(k, 1), int) and probe.get(k, 1) > 0, f"Deployment: {name}.{k} must be > 0")


def check_resources(where, res):
    req, lim = res.get("requests", {}) or {}, res.get("limits", {}) or {}
    for kind in ("cpu", "memory"):
        if not (check(kind in req, f"{where}: resources.requests.{kind} missing")
                and check(kind in lim, f"{where}: resources.limits.{kind} missing")):
            continue
        conv = cpu if kind == "cpu" else mem
        try:
            check(0 < conv(req[kind]) <= conv(lim[kind]),
                  f"{where}: requests.{kind} {req[kind]} must be > 0 and <= limits.{kind} {lim[kind]}")
        except ValueError as e:
            check(False, f"{where}: {e}")


def check_k8s(k8s_dir, df):
    docs = {}
    files = sorted(f for f in os.listdir(k8s_dir) if f.endswith((".yaml", ".yml")))
    check(files, f"{k8s_dir}: no manifests")
    for f in files:
        try:
            loaded = load_all(os.path.join(k8s_dir, f))
        except yaml.YAMLError as e:
            check(False, f"{f}: YAML error: {e}")
            continue
        for d in loaded:
            if not check(isinstance(d, dict), f"{f}: document is not a mapping"):
                continue
            check(d.get("apiVersion"), f"{f}: apiVersion missing")
            check(d.get("kind"), f"{f}: kind missing")
            if d.get("kind") != "Kustomization":
                check((d.get("metadata") or {}).get("name"), f"{f}: metadata.name missing")
            docs.setdefault(d.get("kind"), []).append((f, d))

    # Kustomization lists every manifest, and only existing ones, except the batch Jobs' files
    # (a Job would run again on every `kubectl apply -k`).
    kust = docs.get("Kustomization", [])
    job_files = {jf for jf, _ in docs.get("Job", [])}
    if check(len(kust) == 1, "k8s: exactly one kustomization.yaml expected"):
        res = kust[0][1].get("resources", []) or []
        check(not set(res) & job_files,
              f"kustomization lists {sorted(set(res) & job_files)}: a Job must not be in it "
              "(it would run on every apply)")
        want = set(files) - {kust[0][0]} - job_files
        check(set(res) - job_files == want,
              f"kustomization resources {sorted(set(res) - job_files)} != manifests {sorted(want)}")

    deps = docs.get("Deployment", [])
    if not check(len(deps) == 1, "k8s: exactly one Deployment expected"):
        return
    f, dep = deps[0]
    check(dep["apiVersion"] == "apps/v1", "Deployment: apiVersion apps/v1")
    spec = dep.get("spec", {})
    tmpl = spec.get("template", {})
    pod_labels = (tmpl.get("metadata", {}) or {}).get("labels", {}) or {}
    sel = (spec.get("selector", {}) or {}).get("matchLabels", {}) or {}
    check(sel and all(pod_labels.get(k) == v for k, v in sel.items()),
          f"Deployment: selector {sel} does not match the pod labels {pod_labels}")
    check(isinstance(spec.get("replicas", 1), int) and spec.get("replicas", 1) >= 2,
          "Deployment: at least 2 replicas")
    pod = tmpl.get("spec", {}) or {}
    containers = pod.get("containers", []) or []
    if not check(len(containers) >= 1, "Deployment: no containers"):
        return
    c = containers[0]
    check(c.get("image"), "Deployment: container image missing")
    env = env_map(c)

    ports = {p.get("name"): p.get("containerPort") for p in c.get("ports", []) or []}
    check(ports.get("grpc") == 50051 and ports.get("health") == 50052,
          f"Deployment: ports grpc=50051 and health=50052 expected, got {ports}")
    check(set(v for v in ports.values()) <= df["expose"],
          f"Deployment: container ports {ports} not all EXPOSEd by the Dockerfile {df['expose']}")
    health_port = int(env.get("REMESH_HEALTH_PORT", 50052))
    check(health_port == ports.get("health"), "Deployment: REMESH_HEALTH_PORT != the health containerPort")
    listen = str(env.get("REMESH_LISTEN", "0.0.0.0:50051"))
    check(listen.rsplit(":", 1)[-1] == str(ports.get("grpc")) and not listen.startswith("127."),
          f"Deployment: REMESH_LISTEN {listen} must listen on all interfaces on the grpc port")

    for probe in ("livenessProbe", "readinessProbe"):
        check_probe(probe, c.get(probe), health_port)
    if "startupProbe" in c:
        check_probe("startupProbe", c["startupProbe"], health_port)
    check_resources("Deployment", c.get("resources", {}) or {})

    # Grace period > preStop + drain (>= the longest job) + shutdown grace.
    grace = pod.get("terminationGracePeriodSeconds")
    limit = env.get("REMESH_JOB_TIME_LIMIT")
    if check(isinstance(grace, int), "Deployment: terminationGracePeriodSeconds must be set") and \
            check(limit is not None, "Deployment: REMESH_JOB_TIME_LIMIT must be set (the grace depends on it)"):
        pre = 0
        cmd = (((c.get("lifecycle") or {}).get("preStop") or {}).get("exec") or {}).get("command") or []
        if len(cmd) == 2 and cmd[0] == "sleep":
            pre = int(cmd[1])
        drain = float(env.get("REMESH_DRAIN_TIMEOUT", SERVER_DRAIN_DEFAULT))
        sgrace = float(env.get("REMESH_SHUTDOWN_GRACE", SERVER_GRACE_DEFAULT))
        check(drain >= float(limit),
              f"Deployment: REMESH_DRAIN_TIMEOUT {drain} < job time limit {limit}: running jobs would be cut on rollout")
        check(grace > pre + drain + sgrace,
              f"Deployment: terminationGracePeriodSeconds {grace} must exceed preStop {pre} + drain {drain}"
              f" + shutdown grace {sgrace} (job time limit {limit})")
        lp = c.get("livenessProbe") or {}
        if "terminationGracePeriodSeconds" in lp:
            check(0 < lp["terminationGracePeriodSeconds"] < grace,
                  "Deployment: livenessProbe.terminationGracePeriodSeconds must be > 0 and < the pod's")

    # Non-root, and the same uid as the image's USER.
    psc, csc = pod.get("securityContext", {}) or {}, c.get("securityContext", {}) or {}
    check(psc.get("runAsNonRoot") or csc.get("runAsNonRoot"), "Deployment: runAsNonRoot: true")
    uid = csc.get("runAsUser", psc.get("runAsUser"))
    image_uid = numeric_uid(df["users"].get("runtime"))
    check(uid is None or uid == image_uid, f"Deployment: runAsUser {uid} != the image's USER {image_uid}")
    check(csc.get("allowPrivilegeEscalation") is False, "Deployment: allowPrivilegeEscalation: false")
    if csc.get("readOnlyRootFilesystem"):
        mounts = {m.get("mountPath") for m in c.get("volumeMounts", []) or []}
        check("/tmp" in mounts, "Deployment: a read-only root needs a writable /tmp volume")
        vols = {v.get("name") for v in pod.get("volumes", []) or []}
        for m in c.get("volumeMounts", []) or []:
            check(m.get("name") in vols, f"Deployment: volumeMount {m.get('name')} has no volume")

    # Workers from the CPU limit must reference this container.
    w = env.get("REMESH_WORKERS")
    if isinstance(w, dict) and "resourceFieldRef" in w:
        ref = w["resourceFieldRef"]
        check(ref.get("containerName") == c.get("name"),
              "Deployment: REMESH_WORKERS resourceFieldRef must name this container")

    # Services: a headless one for client-side round_robin, selectors matching the pods.
    services = docs.get("Service", [])
    check(any((s.get("spec") or {}).get("clusterIP") == "None" for _, s in services),
          "k8s: a headless Service (clusterIP: None) is required for client-side round_robin")
    for sf, s in services:
        ss = s.get("spec", {}) or {}
        ssel = ss.get("selector", {}) or {}
        check(ssel and all(pod_labels.get(k) == v for k, v in ssel.items()),
              f"{sf}: Service selector {ssel} does not match the pod labels")
        for p in ss.get("ports", []) or []:
            tp = p.get("targetPort", p.get("port"))
            check(tp in ports or tp in ports.values(),
                  f"{sf}: targetPort {tp} is not a container port {ports}")
            check(tp not in ("health", 50052), f"{sf}: do not expose the health-only port through the Service")

    for jf, job in docs.get("Job", []):
        check_job(jf, job, docs, dep, pod_labels, df)

    for kind in ("PodDisruptionBudget",):
        for pf, p in docs.get(kind, []):
            psel = ((p.get("spec") or {}).get("selector") or {}).get("matchLabels", {}) or {}
            check(psel and all(pod_labels.get(k) == v for k, v in psel.items()),
                  f"{pf}: {kind} selector does not match the pod labels")
    for hf, h in docs.get("HorizontalPodAutoscaler", []):
        ref = (h.get("spec") or {}).get("scaleTargetRef") or {}
        check(ref.get("kind") == "Deployment" and ref.get("name") == dep["metadata"]["name"],
              f"{hf}: scaleTargetRef must name the Deployment")
        hs = h.get("spec") or {}
        check(1 <= hs.get("minReplicas", 1) <= hs.get("maxReplicas", 0), f"{hf}: minReplicas <= maxReplicas")


def server_target(value):
    """(host, port) of a gRPC target: HOST:PORT, dns:HOST:PORT or dns:///HOST:PORT."""
    v = str(value)
    for prefix in ("dns:///", "dns:"):
        if v.startswith(prefix):
            v = v[len(prefix):]
            break
    host, sep, port = v.rpartition(":")
    if not sep or not port.isdigit():
        return v, None
    return host, int(port)


def check_job(f, job, docs, dep, dep_pod_labels, df):
    """A batch Job: `remesh-client batch IN OUT --server <the headless Service>:<port> ...` from
    the Deployment's image, on a declared volume, as the Deployment's non-root user."""
    name = f"{f}: Job {(job.get('metadata') or {}).get('name')}"
    check(job.get("apiVersion") == "batch/v1", f"{name}: apiVersion batch/v1 (got {job.get('apiVersion')})")
    spec = job.get("spec", {}) or {}
    bl = spec.get("backoffLimit")
    check(isinstance(bl, int) and 0 <= bl <= 10, f"{name}: backoffLimit must be set and small (0..10), got {bl}")
    tmpl = spec.get("template", {}) or {}
    pod = tmpl.get("spec", {}) or {}
    check(pod.get("restartPolicy") in ("OnFailure", "Never"),
          f"{name}: restartPolicy must be OnFailure or Never (got {pod.get('restartPolicy')})")
    labels = (tmpl.get("metadata", {}) or {}).get("labels", {}) or {}
    for sf, svc in docs.get("Service", []):
        ssel = (svc.get("spec") or {}).get("selector", {}) or {}
        check(not (ssel and all(labels.get(k) == v for k, v in ssel.items())),
              f"{name}: the pod labels {labels} match {sf}'s selector: the Service would send jobs to it")
    containers = pod.get("containers", []) or []
    if not check(len(containers) == 1, f"{name}: one container expected"):
        return
    c = containers[0]
    dep_c = ((((dep.get("spec") or {}).get("template") or {}).get("spec") or {}).get("containers") or [{}])[0]
    check(c.get("image") == dep_c.get("image"),
          f"{name}: image {c.get('image')} is not the Deployment's {dep_c.get('image')}")
    # The image's ENTRYPOINT starts the server: the Job must name the client as its command.
    command = c.get("command") or []
    argv = [str(a) for a in command + (c.get("args") or [])]
    check(command and os.path.basename(str(command[0])) == "remesh-client",
          f"{name}: command must be the client binary (/usr/local/bin/remesh-client; the image's "
          f"entrypoint starts the server), got {command}")
    if not check(len(argv) >= 2 and argv[1] == "batch", f"{name}: must run `remesh-client batch`, got {argv}"):
        return
    # remesh-client's flags without a value; every other --flag takes one.
    switches = {"--adapt", "--untangle", "--glb-plain", "--quiet", "--help", "-h"}
    positional, opts, i = [], {}, 2
    while i < len(argv):
        a = argv[i]
        if a.startswith("--"):
            key, eq, val = a.partition("=")
            if eq:
                opts[key] = val
            elif key not in switches and i + 1 < len(argv):
                opts[key] = argv[i + 1]
                i += 1
            else:
                opts[key] = True
        else:
            positional.append(a)
        i += 1
    check(len(positional) == 2, f"{name}: batch takes IN_DIR|LIST and OUT_DIR, got {positional}")
    jobs = str(opts.get("--jobs", "1"))
    check(jobs.isdigit() and int(jobs) >= 1, f"{name}: --jobs {jobs} must be a positive number")

    # --server: the headless Service (in this namespace or named with one) and its port.
    server = opts.get("--server")
    if check(isinstance(server, str), f"{name}: --server TARGET missing"):
        host, port = server_target(server)
        labels_ = host.split(".")
        headless = {(s.get("metadata") or {}).get("name"): s for _, s in docs.get("Service", [])
                    if (s.get("spec") or {}).get("clusterIP") == "None"}
        svc = headless.get(labels_[0])
        if check(svc is not None,
                 f"{name}: --server {server} does not name a headless Service ({sorted(headless)})"):
            check(len(labels_) == 1 or (len(labels_) >= 3 and labels_[2] == "svc"),
                  f"{name}: --server host {host} must be SERVICE or SERVICE.NAMESPACE.svc[.cluster.local]")
            sports = [p.get("port") for p in (svc.get("spec") or {}).get("ports", []) or []]
            check(port in sports, f"{name}: --server port {port} is not the Service's port {sports}")
        env = env_map(c)
        for var in re.findall(r"\$\(([A-Za-z_][A-Za-z0-9_]*)\)", server):
            check(var in env, f"{name}: --server uses $({var}) but the container has no env {var}")

    # The inputs and outputs are on a mounted volume; every mount has a declared volume, and a
    # claim is declared among the manifests.
    mounts = c.get("volumeMounts", []) or []
    vols = {v.get("name"): v for v in pod.get("volumes", []) or []}
    claims = {(d.get("metadata") or {}).get("name") for _, d in docs.get("PersistentVolumeClaim", [])}
    for m in mounts:
        v = vols.get(m.get("name"))
        if not check(v is not None, f"{name}: volumeMount {m.get('name')} has no volume"):
            continue
        if "persistentVolumeClaim" in v:
            cn = (v["persistentVolumeClaim"] or {}).get("claimName")
            check(cn in claims, f"{name}: volume {m.get('name')} claims {cn!r}, not a declared "
                                f"PersistentVolumeClaim ({sorted(c_ for c_ in claims if c_)})")
    for p in positional:
        check(any(p == m.get("mountPath") or p.startswith(str(m.get("mountPath")).rstrip("/") + "/")
                  for m in mounts),
              f"{name}: {p} is not on a mounted volume ({[m.get('mountPath') for m in mounts]})")

    # Non-root, as the Deployment (and the image) run.
    psc, csc = pod.get("securityContext", {}) or {}, c.get("securityContext", {}) or {}
    dpod = ((dep.get("spec") or {}).get("template") or {}).get("spec") or {}
    dep_uid = (dep_c.get("securityContext") or {}).get("runAsUser",
                                                       (dpod.get("securityContext") or {}).get("runAsUser"))
    check(psc.get("runAsNonRoot") or csc.get("runAsNonRoot"), f"{name}: runAsNonRoot: true")
    uid = csc.get("runAsUser", psc.get("runAsUser"))
    check(uid == dep_uid, f"{name}: runAsUser {uid} != the Deployment's {dep_uid}")
    image_uid = numeric_uid(df["users"].get("runtime"))
    check(uid == image_uid, f"{name}: runAsUser {uid} != the image's USER {image_uid}")
    check(csc.get("allowPrivilegeEscalation") is False, f"{name}: allowPrivilegeEscalation: false")
    check_resources(name, c.get("resources", {}) or {})


def check_compose(path, df):
    try:
        comp = load_all(path)
    except yaml.YAMLError as e:
        check(False, f"compose.yaml: YAML error: {e}")
        return
    if not check(len(comp) == 1 and isinstance(comp[0], dict), "compose.yaml: one mapping expected"):
        return
    svc = (comp[0].get("services") or {}).get("remesh-server")
    if not check(isinstance(svc, dict), "compose.yaml: service remesh-server missing"):
        return
    b = svc.get("build") or {}
    check(b.get("dockerfile") == "docker/Dockerfile" and "BASE" in (b.get("args") or {}),
          "compose.yaml: build from docker/Dockerfile with a BASE build arg")
    hc = svc.get("healthcheck") or {}
    test = hc.get("test")
    test_s = " ".join(test) if isinstance(test, list) else str(test)
    check("remesh-client" in test_s and "health" in test_s, "compose.yaml: healthcheck through remesh-client health")
    for k in ("interval", "timeout"):
        try:
            check(k in hc and duration(hc[k]) > 0, f"compose.yaml: healthcheck.{k} missing")
        except ValueError as e:
            check(False, f"compose.yaml: {e}")
    env = svc.get("environment") or {}
    if isinstance(env, list):
        env = dict(e.split("=", 1) for e in env)
    for k in ("REMESH_WORKERS", "REMESH_MAX_QUEUE", "REMESH_MAX_MESH_BYTES", "REMESH_MAX_VERTICES",
              "REMESH_JOB_TIME_LIMIT"):
        check(str(env.get(k, "")).strip() != "", f"compose.yaml: environment {k} (a service limit) missing")
    check(svc.get("stop_signal", "SIGTERM") == "SIGTERM", "compose.yaml: stop_signal SIGTERM")
    try:
        grace = duration(svc.get("stop_grace_period", "10s"))
        limit = float(env.get("REMESH_JOB_TIME_LIMIT", 0))
        drain = float(env.get("REMESH_DRAIN_TIMEOUT", SERVER_DRAIN_DEFAULT))
        sgrace = float(env.get("REMESH_SHUTDOWN_GRACE", SERVER_GRACE_DEFAULT))
        check(drain >= limit, f"compose.yaml: REMESH_DRAIN_TIMEOUT {drain} < job time limit {limit}")
        check(grace > drain + sgrace,
              f"compose.yaml: stop_grace_period {grace}s must exceed drain {drain}s + shutdown grace {sgrace}s")
    except ValueError as e:
        check(False, f"compose.yaml: {e}")
    lim = (((svc.get("deploy") or {}).get("resources") or {}).get("limits")) or {}
    check("cpus" in lim and "memory" in lim, "compose.yaml: deploy.resources.limits cpus and memory")
    if "cpus" in lim and str(env.get("REMESH_WORKERS", "")).isdigit():
        check(int(env["REMESH_WORKERS"]) <= float(lim["cpus"]) + 1e-9,
              "compose.yaml: REMESH_WORKERS exceeds the CPU limit")
    published = []
    for p in svc.get("ports") or []:
        s = str(p)
        published.append(int(s.rsplit(":", 1)[-1].split("/")[0]))
        check(s.count(":") >= 2 or "127.0.0.1" in s, f"compose.yaml: port {s} should bind an explicit host address")
    check(50051 in published, "compose.yaml: the gRPC port 50051 must be published")
    check(set(published) <= df["expose"], "compose.yaml: published ports not EXPOSEd by the Dockerfile")


# --self-test: each mutation of a copy of docker/ must make the checker fail.
MUTATIONS = [
    ("k8s/deployment.yaml", "terminationGracePeriodSeconds: 660", "terminationGracePeriodSeconds: 30"),
    ("k8s/deployment.yaml", "              port: 50052\n              service: remesh.v1.Remesher",
     "              port: health\n              service: remesh.v1.Remesher"),
    ("k8s/deployment.yaml", "          livenessProbe:\n            grpc:", "          livenessProbe:\n            tcpSocket:"),
    ("k8s/deployment.yaml", "              memory: 2Gi", "              memory: 8Gi"),
    ("k8s/deployment.yaml", "runAsUser: 10001", "runAsUser: 0"),
    ("k8s/service.yaml", "\n  clusterIP: None", "\n  type: ClusterIP"),
    ("k8s/service.yaml", "    app.kubernetes.io/name: remesh-server\n  ports:", "    app: other\n  ports:"),
    ("k8s/pdb.yaml", "matchLabels:\n      app.kubernetes.io/name: remesh-server", "matchLabels:\n      app.kubernetes.io/name: nope"),
    ("k8s/kustomization.yaml", "  - hpa.yaml\n", ""),
    ("compose.yaml", "stop_grace_period: 630s", "stop_grace_period: 10s"),
    ("compose.yaml", 'REMESH_DRAIN_TIMEOUT: "600"', 'REMESH_DRAIN_TIMEOUT: "30"'),
    ("k8s/deployment.yaml", "value: \"600\"\n            - name: REMESH_SHUTDOWN_GRACE",
     "value: \"10\"\n            - name: REMESH_SHUTDOWN_GRACE"),
    ("compose.yaml", "\"remesh-client health --server", "\"true --server"),
    ("Dockerfile", "STOPSIGNAL SIGTERM", "STOPSIGNAL SIGKILL"),
    ("Dockerfile", "EXPOSE 50051 50052", "EXPOSE 50051"),
    ("k8s/deployment.yaml", "  replicas: 3", "  replicas: 3\n  bad: [unclosed"),
    ("k8s/batch-job.yaml", "apiVersion: batch/v1", "apiVersion: batch/v1beta1"),
    ("k8s/batch-job.yaml", "restartPolicy: OnFailure", "restartPolicy: Always"),
    ("k8s/batch-job.yaml", 'command: ["/usr/local/bin/remesh-client"]', 'command: ["/usr/local/bin/remesh-server"]'),
    ("k8s/batch-job.yaml", 'command: ["/usr/local/bin/remesh-client"]', "# no command: the entrypoint"),
    ("k8s/batch-job.yaml", "            - batch\n", "            - submit\n"),
    ("k8s/batch-job.yaml", "dns:///remesh-headless.", "dns:///remesh-server."),
    ("k8s/batch-job.yaml", ".svc.cluster.local:50051", ".svc.cluster.local:50052"),
    ("k8s/batch-job.yaml", "$(POD_NAMESPACE).svc", "$(NAMESPACE).svc"),
    ("k8s/batch-job.yaml", "claimName: remesh-batch-data", "claimName: remesh-data"),
    ("k8s/batch-job.yaml", "              mountPath: /data", "              mountPath: /mnt"),
    ("k8s/batch-job.yaml", "runAsUser: 10001", "runAsUser: 0"),
    ("k8s/batch-job.yaml", "runAsNonRoot: true", "runAsNonRoot: false"),
    ("k8s/batch-job.yaml", "              memory: 256Mi", "              memory: 2Gi"),
    ("k8s/batch-job.yaml", "  template:\n    metadata:\n      labels:\n        app.kubernetes.io/name: remesh-batch",
     "  template:\n    metadata:\n      labels:\n        app.kubernetes.io/name: remesh-server"),
    ("k8s/batch-job.yaml", "  backoffLimit: 3", "  backoffLimit: 100"),
    ("k8s/kustomization.yaml", "  - hpa.yaml\n", "  - hpa.yaml\n  - batch-job.yaml\n"),
]


def self_test(docker):
    import shutil
    import tempfile
    bad = 0
    for i, (rel, old, new) in enumerate(MUTATIONS):
        with tempfile.TemporaryDirectory() as tmp:
            copy = os.path.join(tmp, "docker")
            shutil.copytree(docker, copy)
            path = os.path.join(copy, rel)
            text = open(path, encoding="utf-8").read()
            if old not in text:
                print(f"self-test {i}: pattern not in {rel}: {old!r} (update MUTATIONS)")
                bad += 1
                continue
            open(path, "w", encoding="utf-8").write(text.replace(old, new, 1))
            failures.clear()
            rc = run_checks(copy)
            if rc == 0:
                print(f"self-test {i}: mutation of {rel} ({old!r} -> {new!r}) was not detected")
                bad += 1
    failures.clear()
    if bad:
        print(f"{bad} of {len(MUTATIONS)} mutations not detected")
        return 1
    print(f"deploy self-test: all {len(MUTATIONS)} mutations detected")
    return 0


def main(argv):
    if len(argv) == 3 and argv[1] == "--self-test":
        return self_test(argv[2])
    if len(argv) != 2:
        print(__doc__)
        return 2
    rc = run_checks(argv[1])
    for f in failures:
        print("FAIL:", f)
    if rc:
        print(f"{len(failures)} deployment check(s) failed")
    else:
        print("deploy: Dockerfile, compose.yaml and k8s manifests are consistent")
    return rc


def run_checks(docker):
    df_path = os.path.join(docker, "Dockerfile")
    if not check(os.path.isfile(df_path), f"{df_path} missing"):
        df = {"expose": set(), "users": {}, "stages": [], "args_before_from": set(),
              "healthcheck": None, "stopsignal": None, "entrypoint": None}
    else:
        df = parse_dockerfile(df_path)
        check_dockerfile(df)
    check_k8s(os.path.join(docker, "k8s"), df)
    check_compose(os.path.join(docker, "compose.yaml"), df)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
