"""Every record and statistic of the shipped designs, as JSON, to compare two versions of lvctrl.

``python3 tools/compare_records.py OUT.json [--full]`` (run once per version, then compare the files):
for every design in ``designs/``, ``verify`` on one seed with an SRS window (its summary and a
sha256 of every record array) and on seeds [0, 1, 2]; the per-hold law path (a nonlinear law, a
digital controller of a four-hold period); a two-design ``compare``; with ``--full``, every design
flown 0-90 s on nine seeds batched too (the recursion's batching and the force limiter).  Used for
the refactors of issue 36 and the kernels of issue 37: every summary and digest identical before
and after.
"""

import hashlib
import json
import pathlib
import sys
from collections.abc import Mapping

import control
import numpy as np

from lvctrl.design._controllers import shipped_design
from lvctrl.sim._verification.verify import verify
from lvctrl.studies._compare import compare

ROOT = pathlib.Path(__file__).resolve().parents[1]


def _walk(h, key, value) -> None:
    if isinstance(value, np.ndarray):
        h.update(key.encode())
        h.update(np.ascontiguousarray(value).tobytes())
    elif isinstance(value, Mapping):  # a dict, or a verification's SeriesByPoint (every series read)
        for k in sorted(value, key=str):
            _walk(h, f"{key}.{k}", value[k])
    elif isinstance(value, (tuple, list)) and value and isinstance(value[0], np.ndarray):
        for i, x in enumerate(value):
            _walk(h, f"{key}.{i}", x)


def digest(records) -> str:
    """A sha256 of every array of a result's records (:class:`lvctrl.sim._metrics.histories.FlightRecords`)."""
    h = hashlib.sha256()
    fields = vars(records) if hasattr(records, "__dict__") else {
        f: getattr(records, f) for f in records.__dataclass_fields__}
    for k in sorted(fields):
        _walk(h, k, fields[k])
    return h.hexdigest()[:16]


def _json(result) -> str:
    return json.dumps(result.summary(), sort_keys=True, default=str)


def main(path: str, full: bool = False) -> None:
    out = {}
    if full:  # whole flights, nine seeds batched (every batching path of the recursion, the limiter)
        for name in sorted(p.stem for p in (ROOT / "designs").glob("*.toml")):
            rs = verify(shipped_design(name), span_s=(0.0, 90.0), seeds=list(range(9)))
            out[f"{name}_full"] = {"many": [_json(x) for x in rs], "many_rec": [digest(x.records) for x in rs]}
    for name in sorted(p.stem for p in (ROOT / "designs").glob("*.toml")):
        r = verify(shipped_design(name), span_s=(20.0, 30.0), srs_window=(25.0, 27.0))
        rs = verify(shipped_design(name), span_s=(20.0, 30.0), seeds=[0, 1, 2])
        out[name] = {"one": _json(r), "rec": digest(r.records), "lat": repr(r.lateral),
                     "many": [_json(x) for x in rs], "many_rec": [digest(x.records) for x in rs]}
    passive = ROOT / "designs" / "passive_30hz.toml"
    law = control.nlsys(lambda t, x, u, p: x, lambda t, x, u, p: -2000.0 * np.tanh(u[:1] / 0.01),
                        inputs=["v_payload_m_s"], outputs=["u"], states=1, dt=1 / 400)
    out["law"] = _json(verify(passive, span_s=(20.0, 22.0), controller=law))
    period = control.ss(control.c2d(control.tf([-3000.0], [1 / 60.0, 1]), 4 / 400), inputs=["v_payload_m_s"],
                        outputs=["u"])
    r = verify(passive, span_s=(20.0, 22.0), controller=period)
    out["period"], out["period_rec"] = _json(r), digest(r.records)
    rows = compare([ROOT / "designs" / "pid_32hz.toml", ROOT / "designs" / "ppf_thesis_32hz.toml"], n_seeds=4,
                   span_s=(20.0, 40.0))
    out["compare"] = [repr(r) for r in rows]
    pathlib.Path(path).write_text(json.dumps(out, indent=1, sort_keys=True))
    print(f"{len(out)} entries written to {path}")


if __name__ == "__main__":
    main(sys.argv[1], "--full" in sys.argv[2:])
