"""Turn pydantic validation errors into one-line messages naming field, value and allowed range."""

from typing import Any

from pydantic import BaseModel, ValidationError

from railregen.errors import RailregenInputError


def _models_in(annotation: Any) -> list[type[BaseModel]]:
    out = []
    for cand in (annotation, *getattr(annotation, "__args__", ())):
        if isinstance(cand, type) and issubclass(cand, BaseModel):
            out.append(cand)
    return out


def _tag_of(model: type[BaseModel]) -> Any:
    f = model.model_fields.get("type")
    return f.default if f is not None else None


def _walk(model: type[BaseModel], loc: tuple) -> tuple[Any, list[str], list[type[BaseModel]]]:
    """Walk a location through nested models and tagged unions.

    Returns the last FieldInfo found, the location with union tags removed, and the candidate
    models at the end of the walk.
    """
    info = None
    clean: list[str] = []
    candidates: list[type[BaseModel]] = [model]
    for part in loc:
        if not isinstance(part, str):
            clean.append(str(part))
            continue
        tagged = [m for m in candidates if _tag_of(m) == part and len(candidates) > 1]
        if tagged:
            candidates = tagged
            continue
        owners = [m for m in candidates if part in m.model_fields]
        clean.append(part)
        if not owners:
            info = None
            candidates = []
            continue
        info = owners[0].model_fields[part]
        candidates = _models_in(info.annotation)
    return info, clean, candidates


def allowed_range(info: Any) -> str:
    """Human-readable allowed range of a numeric field from its constraints."""
    if info is None:
        return ""
    lo = hi = None
    lo_open = hi_open = False
    for m in info.metadata:
        if getattr(m, "gt", None) is not None:
            lo, lo_open = m.gt, True
        if getattr(m, "ge", None) is not None:
            lo, lo_open = m.ge, False
        if getattr(m, "lt", None) is not None:
            hi, hi_open = m.lt, True
        if getattr(m, "le", None) is not None:
            hi, hi_open = m.le, False
    if lo is None and hi is None:
        return ""
    left = ("(" if lo_open else "[") + (f"{lo:g}" if lo is not None else "-inf")
    right = (f"{hi:g}" if hi is not None else "inf") + (")" if hi_open else "]")
    unit = (info.json_schema_extra or {}).get("unit", "") if isinstance(
        info.json_schema_extra, dict) else ""
    return f"{left}, {right}" + (f" {unit}" if unit else "")


def raise_input_error(exc: ValidationError, model: type[BaseModel], prefix: str) -> None:
    """Re-raise the first pydantic error as a one-line :class:`RailregenInputError`."""
    err = exc.errors()[0]
    loc = tuple(err["loc"])
    info, clean, _ = _walk(model, loc)
    name = ".".join(p for p in (prefix, *clean) if p)
    if err["type"] == "extra_forbidden":
        _, _, parents = _walk(model, loc[:-1])
        allowed = ", ".join(parents[0].model_fields) if parents else ""
        raise RailregenInputError(f"{name}: unknown field (allowed: {allowed})") from None
    if err["type"] == "value_error":
        msg = err["msg"].removeprefix("Value error, ")
        raise RailregenInputError(f"{name}: {msg}") from None
    rng = allowed_range(info)
    text = f"{name} = {err.get('input')!r}: {err['msg']}"
    if rng:
        text += f" (allowed range {rng})"
    raise RailregenInputError(text) from None


def validate(model: type[BaseModel], data, prefix: str = ""):
    """``model.model_validate(data)``, re-raising errors as one-line input errors."""
    try:
        return model.model_validate(data)
    except ValidationError as exc:
        raise_input_error(exc, model, prefix)
        raise  # pragma: no cover
