"""Vehicle files as documents: what ``extends`` merges (:func:`resolve_extends`), the shipped
vehicles by name, and the thesis's launch vehicle under a payload of one's own
(:func:`own_payload_chain`), before ``lvctrl.model._vehicle.vehicle_from_dict`` builds
the checked :class:`~lvctrl.model._vehicle.Vehicle`.

>>> merge_tables({"a": {"x": 1, "y": 2}, "s": [1, 2]}, {"a": {"y": 3}, "s": [9]})
{'a': {'x': 1, 'y': 3}, 's': [9]}
"""

from __future__ import annotations

from importlib import resources
from pathlib import Path

from .._validation import read_toml
from ..errors import FileFormatError

__all__ = ["SHIPPED_VEHICLES", "MAX_EXTENDS_DEPTH", "merge_tables", "resolve_extends", "parent_document",
           "five_component_chain", "own_payload_chain"]

#: The vehicles shipped in ``lvctrl/data/``, by the name ``load_vehicle`` (and ``--vehicle``)
#: also accepts: the thesis's, and the N-DoF example (Inert in three, a Craig-Bampton payload).
SHIPPED_VEHICLES = {"thesis": "thesis.toml", "ndof": "ndof_vehicle.toml"}

#: how deep ``extends`` may chain (a file extending one that extends ...)
MAX_EXTENDS_DEPTH = 8
#: the keys of ``[chain.payload_matrices]`` (and ``payload_lateral``) that name files, relative to
#: the file naming them
_PAYLOAD_FILE_KEYS = ("file", "mass_file", "stiffness_file")


def merge_tables(parent: dict, child: dict) -> dict:
    """``child`` over ``parent``, table by table: a table (dict) in both is merged key by key,
    anything else (a number, a string, an array such as ``[[stages]]`` or
    ``[[chain.masses]]``) is the child's when the child has it.

    """
    out = dict(parent)
    for key, value in child.items():
        if isinstance(value, dict) and isinstance(out.get(key), dict):
            out[key] = merge_tables(out[key], value)
        else:
            out[key] = value
    return out


def _raw_vehicle(name_or_path, relative_to: Path | None) -> tuple[dict, str]:
    """The parsed TOML of a shipped vehicle (``"thesis"``, ``"ndof"``) or a vehicle file
    (relative to ``relative_to``), its payload-matrix files made absolute."""
    if isinstance(name_or_path, str) and name_or_path in SHIPPED_VEHICLES:
        ref = resources.files("lvctrl") / "data" / SHIPPED_VEHICLES[name_or_path]
        with resources.as_file(ref) as real:
            return read_toml(real, "vehicle"), str(real)
    path = Path(name_or_path)
    if not path.is_absolute() and relative_to is not None:
        path = relative_to / path
    return read_toml(path, "vehicle"), str(path)


def resolve_extends(data: dict, source: str = "<dict>", _depth: int = 0) -> dict:
    """A vehicle document with its ``extends`` resolved: ``extends = "thesis"`` (a shipped
    vehicle, :data:`SHIPPED_VEHICLES`) or a path (relative to the file) names the vehicle it
    starts from, and the document gives only what differs, merged table by table
    (:func:`merge_tables`).  The parent's payload-matrix files keep pointing where the parent
    found them; a parent may extend another (at most ``MAX_EXTENDS_DEPTH`` deep)."""
    if "extends" not in data:
        return data
    parent, _ = parent_document(data, source, _depth)
    child = {k: v for k, v in data.items() if k != "extends"}
    return merge_tables(parent, child)


def parent_document(data: dict, source: str = "<dict>", _depth: int = 0) -> tuple[dict, str]:
    """``(document, source)`` of the vehicle ``data`` extends, its own ``extends`` resolved (its
    payload-matrix files made absolute); a ``FileFormatError`` naming ``source``'s ``extends``
    when it names nothing readable."""
    parent_name = data["extends"]
    if not isinstance(parent_name, str) or not parent_name:
        raise FileFormatError(source, "extends", f"got {parent_name!r}; allowed: a shipped vehicle "
                              f"({', '.join(map(repr, SHIPPED_VEHICLES))}) or a vehicle file's path")
    if _depth >= MAX_EXTENDS_DEPTH:
        raise FileFormatError(source, "extends", f"got a chain of more than {MAX_EXTENDS_DEPTH} files "
                              "extending one another (a loop?); allowed: at most that many")
    here = Path(source).parent if Path(source).is_file() else Path.cwd()
    try:
        parent, parent_source = _raw_vehicle(parent_name, here)
    except FileNotFoundError as err:
        raise FileFormatError(source, "extends", f"got {parent_name!r}: {err}") from None
    parent = resolve_extends(parent, parent_source, _depth + 1)
    for table in ("payload_matrices", "payload_lateral"):
        pm = parent.get("chain", {}).get(table)
        if isinstance(pm, dict):
            base = Path(parent_source).parent
            pm = {k: (str(base / v) if k in _PAYLOAD_FILE_KEYS and isinstance(v, str) else v) for k, v in pm.items()}
            parent = merge_tables(parent, {"chain": {table: pm}})
    return parent, parent_source


def five_component_chain(structure: dict) -> dict:
    """The thesis's launch vehicle as ``[chain]`` masses and springs (Lower, Upper, Inert on the
    ``[structure]`` springs, the isolator from the Inert to the payload), for a payload given by
    its own matrices: what a ``[chain]`` with only ``[chain.payload_matrices]`` (and optionally
    ``[chain.payload_lateral]``) stands on.

    >>> st = {"k_lower_upper_n_m": 4e8, "k_upper_inert_n_m": 1e8, "c_lower_upper_n_s_m": 9e4,
    ...       "c_upper_inert_n_s_m": 4.5e4}
    >>> [m["name"] for m in five_component_chain(st)["masses"]]
    ['lower', 'upper', 'inert']
    """
    return {
        "masses": [{"name": "lower", "component": "lower"}, {"name": "upper", "component": "upper"},
                   {"name": "inert", "component": "inert"}],
        "springs": [{"between": ["lower", "upper"], "name": "lower_upper",
                     "stiffness_n_m": structure.get("k_lower_upper_n_m"),
                     "damping_n_s_m": structure.get("c_lower_upper_n_s_m")},
                    {"between": ["upper", "inert"], "name": "upper_inert",
                     "stiffness_n_m": structure.get("k_upper_inert_n_m"),
                     "damping_n_s_m": structure.get("c_upper_inert_n_s_m")},
                    {"between": ["inert", "payload"], "isolator": True}],
        "thrust_at": "lower", "drag_at": "inert",
    }


def own_payload_chain(data: dict, source: str, *, gives_mass: bool) -> dict:
    """A vehicle document whose ``[chain]`` holds only a payload of its own (its matrices, and
    optionally its lateral ones) on the thesis's launch vehicle: the five-component chain under
    it (:func:`five_component_chain`), and, unless the file gives ``[payload] mass_kg``, the
    trajectory's payload mass taken from the matrices' rigid-body mass (a heavier payload flies
    as heavy)."""
    chain = data.get("chain")
    if not isinstance(chain, dict) or "masses" in chain or "springs" in chain or "payload_matrices" not in chain:
        return data
    structure = data.get("structure", {}) if isinstance(data.get("structure"), dict) else {}
    out = dict(data, chain=dict(five_component_chain(structure), **chain))
    if not gives_mass:
        from ._payload import payload_table

        base = Path(source).parent if Path(source).is_file() else None
        own = payload_table(chain["payload_matrices"], source, base)
        mass = float(own.rigid @ own.mass @ own.rigid)
        out["payload"] = dict(out.get("payload", {}), mass_kg=mass)
    return out
