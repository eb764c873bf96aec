"""The sweep's use of its folder (:mod:`magspring.io.sweepstore`): opening the store, counting the stored points."""

from __future__ import annotations

import os
import re
from pathlib import Path
from typing import TYPE_CHECKING, Any

from magspring.errors import InputError

if TYPE_CHECKING:
    from magspring.studies.sweep.spec import SweepSpec


def _points_stored(spec: SweepSpec, out: str | os.PathLike) -> int:
    """Points of the chunk pieces already in a sweep folder (cheap: the manifest's layout and a listing)."""
    from magspring.io.sweepstore import CHUNKS_DIR, read_manifest

    try:
        man = read_manifest(out)
        if man.get("spec_hash") != spec.hash:
            return 0
        sizes = [int(n) for n in man.get("chunk_points", [])]
        names = os.listdir(Path(out).expanduser() / CHUNKS_DIR)
    except (InputError, OSError, TypeError, ValueError):
        return 0
    done = 0
    for name in names:
        m = re.match(r"^chunk-(\d{6,})\.nc$", name)
        if m and int(m.group(1)) < len(sizes):
            done += sizes[int(m.group(1))]
    return min(done, spec.n_points)


def _open_store(spec: SweepSpec, out: str | os.PathLike, *, units: dict[str, tuple[str, str]],
                executor: dict[str, Any], session: str, resume: bool, overwrite: bool) -> tuple[Any, dict[int, Any]]:
    """Open the sweep folder ``out`` for ``spec`` (:meth:`SweepStore.open`): the store and the chunks it holds."""
    import magspring
    from magspring.io.sweepstore import SweepStore

    meta = {"study": spec.name, "spec": spec.to_dict(), "spec_toml": spec.to_toml(),
            "chunk_size": spec.effective_chunk_size, "session_info": executor}
    return SweepStore.open(out, spec_hash=spec.hash, version=magspring.__version__, chunks=spec.chunks, units=units,
                           meta=meta, session=session, resume=resume, overwrite=overwrite)
