#!/usr/bin/python3
"""Offline schema and cross-reference check of the Kubernetes manifests in deploy/k8s.

`kubectl apply --dry-run` needs a cluster, so this walks each document against the model
classes of the Kubernetes Python client (Debian's python3-kubernetes): a model's
`attribute_map` gives its JSON field names, `openapi_types` their types, and its property
setters refuse None for required fields. Then it checks what a schema cannot: that the pieces
name each other correctly (Service, ports, volumes, claims, Secret) and the fleet's own rules.

  /usr/bin/python3 tests/deploy/validate_manifests.py [DIR]              # check DIR (deploy/k8s)
  /usr/bin/python3 tests/deploy/validate_manifests.py --self-test [DIR]  # break copies, expect errors

Caveat: the client's schema is that of its Kubernetes release (22.x: Kubernetes 1.22), so a
field added later is reported as unknown.
"""
import copy
import difflib
import os
import re
import shutil
import sys
import tempfile

try:
    import yaml
    import kubernetes.client as k8s
except ImportError as e:  # e.g. the pyenv python3 on PATH has neither: skip (77), say why
    print(f"validate_manifests: SKIP: {e}: run with /usr/bin/python3 after "
          "apt-get install python3-kubernetes python3-yaml (scripts/install-deps.sh)")
    sys.exit(77)

# apiVersion + kind -> model class. Explicit, so that a kind under the wrong group (e.g.
# apiVersion: v1, kind: StatefulSet) is an error rather than matched by class name.
KINDS = {
    ("apps/v1", "StatefulSet"): k8s.V1StatefulSet,
    ("apps/v1", "Deployment"): k8s.V1Deployment,
    ("v1", "Service"): k8s.V1Service,
    ("v1", "PersistentVolumeClaim"): k8s.V1PersistentVolumeClaim,
    ("v1", "Secret"): k8s.V1Secret,
    ("v1", "ConfigMap"): k8s.V1ConfigMap,
    ("networking.k8s.io/v1", "Ingress"): k8s.V1Ingress,
    ("policy/v1", "PodDisruptionBudget"): k8s.V1PodDisruptionBudget,
}
# Fields the client types as str that Kubernetes parses as a resource.Quantity, which YAML may
# write as a number (nvidia.com/gpu: 1).
QUANTITIES = {
    ("V1ResourceRequirements", "limits"),
    ("V1ResourceRequirements", "requests"),
    ("V1EmptyDirVolumeSource", "size_limit"),
    ("V1PodSpec", "overhead"),
}
KUSTOMIZATION = "kustomization.yaml"
# Manifests that are examples, kept out of kustomization.yaml on purpose.
EXAMPLES = {"secret.example.yaml"}


class UniqueKeyLoader(yaml.SafeLoader):
    """PyYAML keeps the last of two equal keys silently; Kubernetes would refuse the file."""


def _construct_mapping(loader, node, deep=False):
    seen = set()
    for key_node, _ in node.value:
        key = loader.construct_object(key_node, deep=deep)
        if key in seen:
            raise yaml.constructor.ConstructorError(
                None, None, f"duplicate key '{key}'", key_node.start_mark)
        seen.add(key)
    return yaml.SafeLoader.construct_mapping(loader, node, deep)


UniqueKeyLoader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _construct_mapping)

_required_cache = {}


def required_fields(cls):
    """The attributes whose setter raises ValueError on None (client-side validation on)."""
    if cls not in _required_cache:
        cfg = k8s.Configuration()
        cfg.client_side_validation = True
        probe = cls.__new__(cls)
        probe.local_vars_configuration = cfg
        required = set()
        for attr in cls.openapi_types:
            try:
                getattr(cls, attr).fset(probe, None)
            except ValueError:
                required.add(attr)
        _required_cache[cls] = required
    return _required_cache[cls]


def type_name(value):
    return "null" if value is None else {bool: "bool", int: "int", float: "float", str: "string",
                                         list: "list", dict: "mapping"}.get(type(value), type(value).__name__)


def join(path, key):
    return f"{path}.{key}" if path else key


class Checker:
    def __init__(self):
        self.errors = []

    def error(self, where, path, message):
        self.errors.append(f"{where}: {path or '(document)'}: {message}")

    def walk(self, where, path, value, otype, owner=None):
        """Check value against the client's type string otype ('str', 'list[V1Container]', ...)."""
        if value is None:
            return  # explicit null = unset; required fields are checked by the parent
        m = re.fullmatch(r"list\[(.+)\]", otype)
        if m:
            if not isinstance(value, list):
                return self.error(where, path, f"expected a list, got {type_name(value)}")
            for i, item in enumerate(value):
                self.walk(where, f"{path}[{i}]", item, m.group(1), owner)
            return
        m = re.fullmatch(r"dict\(str, (.+)\)", otype)
        if m:
            if not isinstance(value, dict):
                return self.error(where, path, f"expected a mapping, got {type_name(value)}")
            for k, v in value.items():
                if not isinstance(k, str):
                    self.error(where, path, f"key {k!r} must be a string")
                self.walk(where, join(path, k), v, m.group(1), owner)
            return
        if otype == "str":
            if owner in QUANTITIES and isinstance(value, (int, float)) and not isinstance(value, bool):
                return
            if not isinstance(value, str):
                self.error(where, path, f"expected a string, got {type_name(value)} {value!r}"
                           + (" (quote it)" if isinstance(value, (int, float, bool)) else ""))
            return
        if otype == "int":
            if isinstance(value, bool) or not isinstance(value, int):
                self.error(where, path, f"expected an integer, got {type_name(value)} {value!r}")
            return
        if otype == "float":
            if isinstance(value, bool) or not isinstance(value, (int, float)):
                self.error(where, path, f"expected a number, got {type_name(value)} {value!r}")
            return
        if otype == "bool":
            if not isinstance(value, bool):
                self.error(where, path, f"expected true or false, got {type_name(value)} {value!r}")
            return
        if otype == "object":  # the client's rendering of int-or-string (ports, maxUnavailable)
            if isinstance(value, bool) or not isinstance(value, (int, str)):
                self.error(where, path, f"expected an integer or a string, got {type_name(value)} {value!r}")
            return
        if otype == "datetime":
            if not isinstance(value, str):
                self.error(where, path, f"expected a timestamp string, got {type_name(value)}")
            return
        cls = getattr(k8s, otype, None)
        if cls is None or not hasattr(cls, "openapi_types"):
            return self.error(where, path, f"validator does not know type {otype}")
        self.walk_model(where, path, value, cls)

    def walk_model(self, where, path, value, cls):
        if not isinstance(value, dict):
            return self.error(where, path, f"expected a mapping ({cls.__name__}), got {type_name(value)}")
        by_json = {j: a for a, j in cls.attribute_map.items()}
        for key, item in value.items():
            attr = by_json.get(key)
            if attr is None:
                near = difflib.get_close_matches(str(key), by_json, n=1)
                hint = f" (did you mean '{near[0]}'?)" if near else ""
                self.error(where, join(path, key), f"unknown field{hint}")
                continue
            self.walk(where, join(path, key), item, cls.openapi_types[attr], (cls.__name__, attr))
        for attr in sorted(required_fields(cls)):
            if value.get(cls.attribute_map[attr]) is None:
                self.error(where, join(path, cls.attribute_map[attr]), f"missing required field ({cls.__name__})")


def load_dir(directory, checker):
    """[(file, index, document)] for every manifest; kustomization.yaml is checked apart."""
    docs = []
    names = sorted(n for n in os.listdir(directory) if n.endswith((".yaml", ".yml")))
    if not names:
        checker.error(directory, "", "no manifests")
    for name in names:
        try:
            with open(os.path.join(directory, name)) as f:
                loaded = list(yaml.load_all(f, Loader=UniqueKeyLoader))
        except yaml.YAMLError as e:
            checker.error(name, "", f"not valid YAML: {e}")
            continue
        for i, doc in enumerate(d for d in loaded if d is not None):
            docs.append((name, i, doc))
    return docs


def check_kustomization(directory, docs, checker):
    path = os.path.join(directory, KUSTOMIZATION)
    if not os.path.exists(path):
        return checker.error(KUSTOMIZATION, "", "missing")
    kust = next((d for n, _, d in docs if n == KUSTOMIZATION), None)
    if not isinstance(kust, dict):
        return checker.error(KUSTOMIZATION, "", "not a mapping")
    known = {"apiVersion", "kind", "namespace", "resources", "commonLabels", "labels", "images",
             "secretGenerator", "configMapGenerator", "patches", "namePrefix", "nameSuffix"}
    for key in kust:
        if key not in known:
            checker.error(KUSTOMIZATION, key, "unknown or unexpected field")
    if kust.get("apiVersion") != "kustomize.config.k8s.io/v1beta1" or kust.get("kind") != "Kustomization":
        checker.error(KUSTOMIZATION, "", "apiVersion/kind must be kustomize.config.k8s.io/v1beta1 Kustomization")
    resources = kust.get("resources") or []
    for i, res in enumerate(resources):
        if not os.path.exists(os.path.join(directory, str(res))):
            checker.error(KUSTOMIZATION, f"resources[{i}]", f"'{res}' does not exist")
    manifests = {n for n, _, _ in docs if n != KUSTOMIZATION}
    for name in sorted(manifests - set(resources) - EXAMPLES):
        checker.error(KUSTOMIZATION, "resources", f"does not list {name}")


def flag_value(args, flag):
    for i, a in enumerate(args):
        if a == flag and i + 1 < len(args):
            return args[i + 1]
        if isinstance(a, str) and a.startswith(flag + "="):
            return a.split("=", 1)[1]
    return None


def check_references(objects, checker):
    """objects: [(file, kind, doc)] of the documents that passed the schema walk."""
    by_kind = {}
    for name, kind, doc in objects:
        by_kind.setdefault(kind, {})[doc["metadata"]["name"]] = (name, doc)
    services = by_kind.get("Service", {})
    claims = by_kind.get("PersistentVolumeClaim", {})
    secrets = by_kind.get("Secret", {})
    workloads = {**by_kind.get("StatefulSet", {}), **by_kind.get("Deployment", {})}
    pod_labels = []  # (labels, containers) of each workload's pod template

    for wname, (f, w) in workloads.items():
        spec = w.get("spec") or {}
        template = spec.get("template") or {}
        labels = (template.get("metadata") or {}).get("labels") or {}
        pod = template.get("spec") or {}
        containers = (pod.get("containers") or []) + (pod.get("initContainers") or [])
        pod_labels.append((labels, containers))
        if w["kind"] == "StatefulSet":
            svc = spec.get("serviceName")
            if svc not in services:
                checker.error(f, "spec.serviceName", f"names Service '{svc}', which no manifest defines")
            elif (services[svc][1].get("spec") or {}).get("clusterIP") != "None":
                checker.error(f, "spec.serviceName", f"Service '{svc}' must be headless (clusterIP: None)")
        match = (spec.get("selector") or {}).get("matchLabels") or {}
        if not match:
            checker.error(f, "spec.selector.matchLabels", "empty: the selector would match every pod")
        for k, v in match.items():
            if labels.get(k) != v:
                checker.error(f, f"spec.selector.matchLabels.{k}",
                              f"'{v}' does not match the pod template's label ({labels.get(k)!r})")
        volumes = {v.get("name"): v for v in pod.get("volumes") or []}
        templates = {(t.get("metadata") or {}).get("name") for t in spec.get("volumeClaimTemplates") or []}
        for vi, vol in enumerate(pod.get("volumes") or []):
            claim = (vol.get("persistentVolumeClaim") or {}).get("claimName")
            if claim is not None and claim not in claims:
                checker.error(f, f"spec.template.spec.volumes[{vi}].persistentVolumeClaim.claimName",
                              f"names PVC '{claim}', which no manifest defines")
        for ci, c in enumerate(pod.get("containers") or []):
            cpath = f"spec.template.spec.containers[{ci}]"
            ports = c.get("ports") or []
            port_names = {p.get("name") for p in ports if p.get("name")}
            port_numbers = {p.get("containerPort") for p in ports}
            for probe in ("readinessProbe", "livenessProbe", "startupProbe"):
                action = (c.get(probe) or {}).get("httpGet") or (c.get(probe) or {}).get("tcpSocket")
                if not action:
                    continue
                port = action.get("port")
                if (isinstance(port, str) and port not in port_names) or \
                        (isinstance(port, int) and port not in port_numbers):
                    checker.error(f, f"{cpath}.{probe}.port", f"'{port}' is not a port of container '{c.get('name')}'")
            for mi, mount in enumerate(c.get("volumeMounts") or []):
                if mount.get("name") not in volumes and mount.get("name") not in templates:
                    checker.error(f, f"{cpath}.volumeMounts[{mi}].name", f"names volume '{mount.get('name')}', which the pod does not have")
            env_names = {e.get("name") for e in c.get("env") or []}
            for ei, e in enumerate(c.get("env") or []):
                ref = ((e.get("valueFrom") or {}).get("secretKeyRef")) or {}
                if ref and ref.get("name") not in secrets:
                    checker.error(f, f"{cpath}.env[{ei}].valueFrom.secretKeyRef.name",
                                  f"names Secret '{ref.get('name')}', which no manifest (or example) defines")
                elif ref:
                    sdoc = secrets[ref["name"]][1]
                    keys = set((sdoc.get("stringData") or {})) | set((sdoc.get("data") or {}))
                    if ref.get("key") not in keys:
                        checker.error(f, f"{cpath}.env[{ei}].valueFrom.secretKeyRef.key",
                                      f"Secret '{ref['name']}' has no key '{ref.get('key')}'")
            args = [str(a) for a in (c.get("command") or []) + (c.get("args") or [])]
            for ai, a in enumerate(args):
                for var in re.findall(r"(?<!\$)\$\(([A-Za-z_][A-Za-z0-9_]*)\)", a):
                    if var not in env_names:
                        checker.error(f, f"{cpath}.args", f"$({var}) is not an env var of the container")
            # The fleet's own rules for warpvisd containers.
            if "warpvisd" in str(c.get("image", "")) or c.get("name") == "warpvisd":
                # SIGTERM: --drain-seconds for viewers to move, then --stop-timeout for the stop.
                stop = flag_value(args, "--stop-timeout")
                stop = int(stop) if stop and stop.isdigit() else 5
                drain = flag_value(args, "--drain-seconds")
                drain = int(drain) if drain and drain.isdigit() else 10
                grace = pod.get("terminationGracePeriodSeconds", 30)
                if not isinstance(grace, int) or grace <= drain + stop:
                    checker.error(f, "spec.template.spec.terminationGracePeriodSeconds",
                                  f"{grace} must exceed --drain-seconds {drain} + --stop-timeout {stop}, "
                                  "or the drain is SIGKILLed")
                if ((c.get("resources") or {}).get("limits") or {}).get("nvidia.com/gpu") is None:
                    checker.error(f, f"{cpath}.resources.limits", "no nvidia.com/gpu: one GPU per pod")
                if (((c.get("readinessProbe") or {}).get("httpGet")) or {}).get("path") != "/readyz":
                    checker.error(f, f"{cpath}.readinessProbe.httpGet.path", "must be /readyz (503 while draining or full)")
                if (((c.get("livenessProbe") or {}).get("httpGet")) or {}).get("path") != "/healthz":
                    checker.error(f, f"{cpath}.livenessProbe.httpGet.path", "must be /healthz (a full daemon is alive)")
                for flag in ("--token", "--warp-cache", "--data-root"):
                    if flag_value(args, flag) is None:
                        checker.error(f, f"{cpath}.args", f"{flag} missing")
                for mi, mount in enumerate(c.get("volumeMounts") or []):
                    if mount.get("mountPath") == flag_value(args, "--data-root") and mount.get("readOnly") is not True:
                        checker.error(f, f"{cpath}.volumeMounts[{mi}].readOnly", "the data volume must be mounted read-only")

    for sname, (f, s) in services.items():
        spec = s.get("spec") or {}
        selector = spec.get("selector") or {}
        selected = [(l, cs) for l, cs in pod_labels if selector and all(l.get(k) == v for k, v in selector.items())]
        if not selected:
            checker.error(f, "spec.selector", f"selects no pod template ({selector})")
        for pi, p in enumerate(spec.get("ports") or []):
            target = p.get("targetPort")
            if isinstance(target, str):
                for _, cs in selected:
                    if not any(cp.get("name") == target for c in cs for cp in c.get("ports") or []):
                        checker.error(f, f"spec.ports[{pi}].targetPort", f"'{target}' is not a named port of the selected pods")

    for iname, (f, ing) in by_kind.get("Ingress", {}).items():
        spec = ing.get("spec") or {}
        backends = []
        if spec.get("defaultBackend"):
            backends.append(("spec.defaultBackend", spec["defaultBackend"]))
        for ri, rule in enumerate(spec.get("rules") or []):
            for pi, p in enumerate(((rule.get("http") or {}).get("paths")) or []):
                backends.append((f"spec.rules[{ri}].http.paths[{pi}].backend", p.get("backend") or {}))
        for bpath, backend in backends:
            svc = backend.get("service")
            if not svc:
                continue
            if svc.get("name") not in services:
                checker.error(f, f"{bpath}.service.name", f"names Service '{svc.get('name')}', which no manifest defines")
                continue
            sports = (services[svc["name"]][1].get("spec") or {}).get("ports") or []
            port = svc.get("port") or {}
            if "name" in port and port["name"] not in {p.get("name") for p in sports}:
                checker.error(f, f"{bpath}.service.port.name", f"Service '{svc['name']}' has no port named '{port['name']}'")
            if "number" in port and port["number"] not in {p.get("port") for p in sports}:
                checker.error(f, f"{bpath}.service.port.number", f"Service '{svc['name']}' has no port {port['number']}")
            if not port:
                checker.error(f, f"{bpath}.service.port", "missing")
        annotations = (ing.get("metadata") or {}).get("annotations") or {}
        if annotations.get("nginx.ingress.kubernetes.io/upstream-hash-by") != "$arg_dataset":
            checker.error(f, "metadata.annotations", "nginx.ingress.kubernetes.io/upstream-hash-by must be \"$arg_dataset\" (sessions of a dataset stick to one pod)")
        for key in ("proxy-read-timeout", "proxy-send-timeout"):
            if f"nginx.ingress.kubernetes.io/{key}" not in annotations:
                checker.error(f, "metadata.annotations", f"nginx.ingress.kubernetes.io/{key} missing (WebSockets idle for minutes)")


def validate(directory, quiet=False):
    """Returns the list of errors; prints one line per manifest checked unless quiet."""
    checker = Checker()
    docs = load_dir(directory, checker)
    objects = []
    summary = {}
    for name, i, doc in docs:
        if name == KUSTOMIZATION:
            continue
        where = name if i == 0 else f"{name}[{i}]"
        before = len(checker.errors)
        if not isinstance(doc, dict):
            checker.error(where, "", f"expected a mapping, got {type_name(doc)}")
            continue
        key = (doc.get("apiVersion"), doc.get("kind"))
        cls = KINDS.get(key)
        if cls is None:
            checker.error(where, "", f"no model for apiVersion {key[0]!r} kind {key[1]!r}")
            continue
        checker.walk_model(where, "", doc, cls)
        if not ((doc.get("metadata") or {}).get("name")):
            checker.error(where, "metadata.name", "missing required field")
        if len(checker.errors) == before:
            objects.append((name, doc["kind"], doc))
        summary.setdefault(name, []).append(f"{doc['kind']}/{(doc.get('metadata') or {}).get('name')}")
    check_kustomization(directory, docs, checker)
    if len(objects) == sum(len(v) for v in summary.values()):
        check_references(objects, checker)
    else:
        checker.errors.append("(cross-references not checked: fix the schema errors first)")
    if not quiet:
        for name, kinds in summary.items():
            mark = "FAIL" if any(e.startswith(name) for e in checker.errors) else "ok"
            print(f"validate_manifests: {mark}: {name}: {', '.join(kinds)}")
        if os.path.exists(os.path.join(directory, KUSTOMIZATION)):
            mark = "FAIL" if any(e.startswith(KUSTOMIZATION) for e in checker.errors) else "ok"
            print(f"validate_manifests: {mark}: {KUSTOMIZATION}: lists the manifests")
    return checker.errors


# --- self-test: every breakage below must be caught, with the message expected ---------------

def _container(docs):
    return _doc(docs, "statefulset.yaml")["spec"]["template"]["spec"]["containers"][0]


def _doc(docs, name, index=0):
    return docs[name][index]


def _rename(d, old, new):
    d[new] = d.pop(old)


BREAKAGES = [
    ("misspelt key", lambda d: _rename(_container(d)["readinessProbe"], "httpGet", "httpGett"),
     "statefulset.yaml: spec.template.spec.containers[0].readinessProbe.httpGett: unknown field"),
    ("misspelt top-level key", lambda d: _rename(_doc(d, "service.yaml"), "spec", "specs"),
     "service.yaml: specs: unknown field"),
    ("string where an integer goes", lambda d: _doc(d, "statefulset.yaml")["spec"].update(replicas="three"),
     "statefulset.yaml: spec.replicas: expected an integer"),
    ("string where a bool goes", lambda d: _container(d)["volumeMounts"][1].update(readOnly="yes"),
     "volumeMounts[1].readOnly: expected true or false"),
    ("mapping where a list goes", lambda d: _container(d).update(args={"bind": "0.0.0.0"}),
     "containers[0].args: expected a list"),
    ("bool where int-or-string goes", lambda d: _container(d)["livenessProbe"]["httpGet"].update(port=True),
     "livenessProbe.httpGet.port: expected an integer or a string"),
    ("missing required field (container name)", lambda d: _container(d).pop("name"),
     "containers[0].name: missing required field"),
    ("missing required field (StatefulSet selector)", lambda d: _doc(d, "statefulset.yaml")["spec"].pop("selector"),
     "statefulset.yaml: spec.selector: missing required field"),
    ("missing required field (Ingress path type)",
     lambda d: _doc(d, "ingress.yaml")["spec"]["rules"][0]["http"]["paths"][0].pop("pathType"),
     "paths[0].pathType: missing required field"),
    ("unknown kind", lambda d: _doc(d, "service.yaml").update(apiVersion="apps/v1"),
     "no model for apiVersion 'apps/v1' kind 'Service'"),
    ("selector does not match the template's labels",
     lambda d: _doc(d, "statefulset.yaml")["spec"]["selector"]["matchLabels"].update({"app.kubernetes.io/name": "warpvis"}),
     "spec.selector.matchLabels.app.kubernetes.io/name: 'warpvis' does not match"),
    ("serviceName names no Service", lambda d: _doc(d, "statefulset.yaml")["spec"].update(serviceName="warpvis"),
     "spec.serviceName: names Service 'warpvis'"),
    ("Service not headless", lambda d: _doc(d, "service.yaml")["spec"].pop("clusterIP"),
     "must be headless"),
    ("Ingress names a missing port",
     lambda d: _doc(d, "ingress.yaml")["spec"]["rules"][0]["http"]["paths"][0]["backend"]["service"]["port"].update(name="grpc"),
     "service.port.name: Service 'warpvisd' has no port named 'grpc'"),
    ("Ingress names a missing Service",
     lambda d: _doc(d, "ingress.yaml")["spec"]["rules"][0]["http"]["paths"][0]["backend"]["service"].update(name="warpvis"),
     "service.name: names Service 'warpvis'"),
    ("probe port not on the container", lambda d: _container(d)["readinessProbe"]["httpGet"].update(port="metrics"),
     "readinessProbe.port: 'metrics' is not a port"),
    ("volumeMount names no volume", lambda d: _container(d)["volumeMounts"][0].update(name="cache"),
     "volumeMounts[0].name: names volume 'cache'"),
    ("claimName names no PVC",
     lambda d: _doc(d, "statefulset.yaml")["spec"]["template"]["spec"]["volumes"][0]["persistentVolumeClaim"].update(claimName="warp-cache"),
     "claimName: names PVC 'warp-cache'"),
    ("grace period not longer than the drain and the stop",
     lambda d: _doc(d, "statefulset.yaml")["spec"]["template"]["spec"].update(terminationGracePeriodSeconds=35),
     "terminationGracePeriodSeconds: 35 must exceed --drain-seconds 10 + --stop-timeout 25"),
    ("token env var not defined", lambda d: _container(d)["env"].pop(0),
     "$(WARPVIS_TOKEN) is not an env var"),
    ("hash key not the dataset",
     lambda d: _doc(d, "ingress.yaml")["metadata"]["annotations"].update({"nginx.ingress.kubernetes.io/upstream-hash-by": "$remote_addr"}),
     "upstream-hash-by must be"),
    ("manifest left out of the kustomization", lambda d: _doc(d, KUSTOMIZATION)["resources"].remove("pvc.yaml"),
     "kustomization.yaml: resources: does not list pvc.yaml"),
]


def self_test(directory):
    originals = {}
    for name in sorted(os.listdir(directory)):
        if name.endswith((".yaml", ".yml")):
            with open(os.path.join(directory, name)) as f:
                originals[name] = [d for d in yaml.load_all(f, Loader=UniqueKeyLoader) if d is not None]
    failed = 0
    with tempfile.TemporaryDirectory(prefix="validate_manifests.") as tmp:
        def write(docs):
            for n in os.listdir(tmp):
                os.remove(os.path.join(tmp, n))
            for n, ds in docs.items():
                with open(os.path.join(tmp, n), "w") as f:
                    yaml.safe_dump_all(ds, f, sort_keys=False)
        # The copies, unbroken, must pass: otherwise every breakage below is "caught" for free.
        write(originals)
        errors = validate(tmp, quiet=True)
        if errors:
            print("validate_manifests: self-test: FAIL: the unbroken copies do not pass:")
            print("\n".join("  " + e for e in errors))
            return 1
        print("validate_manifests: self-test: ok: the unbroken copies pass")
        for label, breakage, expected in BREAKAGES:
            docs = copy.deepcopy(originals)
            try:
                breakage(docs)
            except (KeyError, IndexError, ValueError, TypeError) as e:
                print(f"validate_manifests: self-test: FAIL: {label}: could not break the manifests ({e!r}); did they change?")
                failed += 1
                continue
            write(docs)
            errors = validate(tmp, quiet=True)
            if any(expected in e for e in errors):
                print(f"validate_manifests: self-test: ok: caught {label}")
            else:
                print(f"validate_manifests: self-test: FAIL: {label} not caught; expected '{expected}', got:")
                print("\n".join("  " + e for e in errors) or "  (no errors)")
                failed += 1
        # A duplicate key cannot survive the YAML round trip above; write one by hand.
        write(originals)
        with open(os.path.join(tmp, "service.yaml"), "a") as f:
            f.write("kind: Service\n")
        errors = validate(tmp, quiet=True)
        if any("duplicate key 'kind'" in e for e in errors):
            print("validate_manifests: self-test: ok: caught duplicate key")
        else:
            print(f"validate_manifests: self-test: FAIL: duplicate key not caught: {errors}")
            failed += 1
    total = len(BREAKAGES) + 1
    print(f"validate_manifests: self-test: {total - failed}/{total} breakages caught")
    return 1 if failed else 0


def main(argv):
    args = [a for a in argv if a != "--self-test"]
    if any(a.startswith("-") for a in args) or len(args) > 1:
        sys.exit(f"usage: {sys.argv[0]} [--self-test] [DIR]")
    default = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "deploy", "k8s")
    directory = os.path.normpath(args[0] if args else default)
    if "--self-test" in argv:
        return self_test(directory)
    errors = validate(directory)
    for e in errors:
        print(f"validate_manifests: error: {e}")
    print(f"validate_manifests: {'FAIL' if errors else 'PASS'}: {directory} ({len(errors)} error(s))")
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
