#!/usr/bin/python3
"""The study's report: DIR/results.json (/work/brief/STUDY_SCHEMA.md) into DIR/charts/*.svg, *.png
and DIR/report.html, one self-contained page (every image and chart inlined as a data: URI, CSS and
JS inline) that works offline.

    /usr/bin/python3 study/study_report.py DIR

Exit 0, or 1 with one line on stderr naming the file and the problem (an unknown schema_version, a
missing required field, a number that is not finite, an image that is not there). Fields the schema
does not know are ignored, so the engine may add them.
"""
import base64
import html
import json
import math
import os
import sys

SCHEMA_VERSION = 1
METRICS = {  # budget metric: (the overall error field, what the page calls it, lower is better)
    "flip": ("flip_mean", "HDR-FLIP mean", True),
    "relmse": ("relmse", "relMSE", True),
    "ssim": ("ssim", "SSIM", False),
}
GROUP_COLOURS = {"baseline": "#555555", "irradiance": "#1f77b4", "ao": "#2ca02c", "fresnel": "#d62728",
                 "eval": "#9467bd", "eta": "#8c564b", "glossy": "#e377c2", "lookup": "#bcbd22", "secondary": "#7f3c8d",
                 "lights": "#ffbb78",
                 "toon": "#ff7f0e"}
OTHER_COLOUR = "#17becf"


class ReportError(Exception):
    pass


# ---------------------------------------------------------------- reading and checking results.json

def reject_constant(name):
    raise ReportError(f"{name} is not a finite number (the schema wants every number finite)")


def need(obj, key, where, kinds=None):
    """obj[key], which must be there (and of one of `kinds` when given)."""
    if not isinstance(obj, dict) or key not in obj:
        raise ReportError(f"missing required field {where}.{key}")
    value = obj[key]
    allowed = kinds if isinstance(kinds, tuple) else (kinds,)
    if kinds is not None and (not isinstance(value, kinds) or isinstance(value, bool) and bool not in allowed):
        raise ReportError(f"{where}.{key} has the wrong type ({type(value).__name__})")
    return value


def need_number(obj, key, where, nullable=False):
    """A finite number, or (nullable) null with a sibling "<key>_note" saying why."""
    value = need(obj, key, where)
    if value is None:
        if not nullable:
            raise ReportError(f"{where}.{key} is null")
        if not isinstance(obj.get(key + "_note"), str):
            raise ReportError(f"{where}.{key} is null without a {key}_note saying why")
        return None
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise ReportError(f"{where}.{key} is not a finite number: {value!r}")
    return value


def check_image(folder, path, where):
    if not isinstance(path, str) or not path:
        raise ReportError(f"{where} is not an image path")
    full = os.path.normpath(os.path.join(folder, path))
    if not os.path.isfile(full):
        raise ReportError(f"{where}: the image {path} is not there")
    return full


def check_results(folder, results):
    """Strict about the version and the fields the page needs; tolerant of any added ones."""
    if not isinstance(results, dict):
        raise ReportError("the top level is not an object")
    version = need(results, "schema_version", "results")
    if version != SCHEMA_VERSION:
        raise ReportError(f"schema_version {version!r}: this report reads schema_version {SCHEMA_VERSION}")
    budget = need(results, "budget", "results", dict)
    metric = need(budget, "metric", "budget", str)
    if metric not in METRICS:
        raise ReportError(f"budget.metric {metric!r}: expected one of {', '.join(METRICS)}")
    need_number(budget, "value", "budget")
    scenes = need(results, "scenes", "results", list)
    if not scenes:
        raise ReportError("results.scenes is empty")
    names = set()
    for s_index, s in enumerate(scenes):
        where = f"scenes[{s_index}]"
        name = need(s, "name", where, str)
        if name in names:
            raise ReportError(f"{where}.name {name!r} appears twice")
        names.add(name)
        where = f"scenes[{name}]"
        film = need(s, "film", where, dict)
        need_number(film, "width", where + ".film")
        need_number(film, "height", where + ".film")
        for m_index, m in enumerate(need(s, "materials", where, list)):
            need(m, "name", f"{where}.materials[{m_index}]", str)
            need(m, "type", f"{where}.materials[{m_index}]", str)
        ref = need(s, "reference", where, dict)
        for key in ("spp_per_half", "seconds", "halves"):
            need_number(ref, key, where + ".reference")
        need_number(ref, "noise", where + ".reference", nullable=True)
        need(ref, "cached", where + ".reference", bool)
        images = need(ref, "images", where + ".reference", dict)
        check_image(folder, need(images, "reference", where + ".reference.images"),
                    where + ".reference.images.reference")
        for i, step in enumerate(need(s, "convergence", where, list)):
            w = f"{where}.convergence[{i}]"
            need_number(step, "spp", w)
            need_number(step, "seconds", w)
            need_number(step, "relmse", w, nullable=True)
            need_number(step, "flip_mean", w, nullable=True)
        variants = need(s, "variants", where, list)
        if not variants:
            raise ReportError(f"{where}.variants is empty")
        ids = set()
        for v_index, v in enumerate(variants):
            w = f"{where}.variants[{v_index}]"
            vid = need(v, "id", w, str)
            if vid in ids:
                raise ReportError(f"{w}.id {vid!r} appears twice")
            ids.add(vid)
            w = f"{where}.variants[{vid}]"
            need(v, "label", w, str)
            need(v, "group", w, str)
            need_number(v, "precompute_seconds", w)
            need_number(v, "frame_seconds", w)
            need(v, "pareto", w, bool)
            overall = need(need(v, "error", w, dict), "overall", w + ".error", dict)
            for key in ("relmse", "flip_mean", "flip_p95", "ssim"):
                need_number(overall, key, w + ".error.overall", nullable=True)
            for mat, errors in v["error"].get("per_material", {}).items():
                for key in ("relmse", "flip_mean", "flip_p95", "ssim"):
                    if key in errors:
                        need_number(errors, key, f"{w}.error.per_material.{mat}", nullable=True)
            vimages = need(v, "images", w, dict)
            check_image(folder, need(vimages, "image", w + ".images"), w + ".images.image")
            check_image(folder, need(vimages, "error_map", w + ".images"), w + ".images.error_map")
        for d_index, d in enumerate(need(s, "decomposition", where, list)):
            w = f"{where}.decomposition[{d_index}]"
            need(d, "material", w, str)
            need_number(d, "total", w, nullable=True)
            need_number(d, "unexplained", w, nullable=True)
            for p_index, p in enumerate(need(d, "parts", w, list)):
                need(p, "name", f"{w}.parts[{p_index}]", str)
                need_number(p, "value", f"{w}.parts[{p_index}]", nullable=True)
        rec = need(s, "recommendation", where, dict)
        overall = need(rec, "overall", where + ".recommendation", dict)
        need(overall, "sentence", where + ".recommendation.overall", str)
        need(overall, "within_budget", where + ".recommendation.overall", bool)
        chosen = overall.get("variant")
        if chosen is not None and chosen not in ids:
            raise ReportError(f"{where}.recommendation.overall.variant {chosen!r} is no variant of the scene")
        if overall.get("path_tracer") is not None:
            traced = need(overall, "path_tracer", where + ".recommendation.overall", dict)
            w = where + ".recommendation.overall.path_tracer"
            need_number(traced, "spp", w)
            need_number(traced, "seconds", w)
            need(traced, "within_budget", w, bool)
        closest = rec.get("closest")
        if closest is not None and closest not in ids:
            raise ReportError(f"{where}.recommendation.closest {closest!r} is no variant of the scene")
    for i, sw in enumerate(results.get("sweeps", [])):
        w = f"sweeps[{i}]"
        need(sw, "sweep", w, str)
        need(sw, "summary", w, str)
        if need_number(sw, "non_finite", w) != 0:
            raise ReportError(f"{w}: the sweep {sw['sweep']} found non-finite values")
        for j, f in enumerate(need(sw, "for", w, list)):
            if need(f, "scene", f"{w}.for[{j}]", str) not in names:
                raise ReportError(f"{w}.for[{j}].scene {f['scene']!r} is no scene of the study")
            need(f, "why", f"{w}.for[{j}]", str)
        for name, path in need(sw, "images", w, dict).items():
            check_image(folder, path, f"{w}.images.{name}")
    return results


def load_results(folder):
    path = os.path.join(folder, "results.json")
    try:
        with open(path, encoding="utf-8") as f:
            results = json.load(f, parse_constant=reject_constant)
    except OSError as e:
        raise ReportError(f"cannot read it: {e.strerror}") from e
    except json.JSONDecodeError as e:
        raise ReportError(f"not JSON: {e.msg} at line {e.lineno}, column {e.colno}") from e
    return check_results(folder, results)


# ---------------------------------------------------------------- numbers as the page shows them

def fmt_number(x, digits=3):
    if x is None:
        return "n/a"
    if isinstance(x, bool):
        return "yes" if x else "no"
    if isinstance(x, int):
        return f"{x:,}"
    if x == 0:
        return "0"
    if abs(x) >= 1e5 or abs(x) < 1e-3:
        return f"{x:.{digits - 1}e}"
    return f"{x:.{digits}g}" if abs(x) < 1000 else f"{x:,.0f}"


def fmt_seconds(s):
    if s is None:
        return "n/a"
    if s == 0:
        return "0 s"
    if s < 1e-3:
        return f"{s * 1e6:.3g} \u00b5s"
    if s < 1:
        return f"{s * 1e3:.3g} ms"
    return f"{s:.3g} s"


def fmt_bytes(b):
    if b is None:
        return "n/a"
    for unit, size in (("MiB", 1 << 20), ("KiB", 1 << 10)):
        if b >= size:
            return f"{b / size:.3g} {unit}"
    return f"{int(b)} B"


def metric_value(errors, metric):
    return errors.get(METRICS[metric][0]) if errors else None


def budget_op(metric):
    return "\u2264" if METRICS[metric][2] else "\u2265"


def coefficient_name(key):
    """a_rho -> "a: \u03c1 term", a_0 -> "a: constant"."""
    return key[0] + (": \u03c1 term" if key.endswith("_rho") else ": constant")


def within_budget(value, budget):
    if value is None:
        return None
    lower_is_better = METRICS[budget["metric"]][2]
    return value <= budget["value"] if lower_is_better else value >= budget["value"]


# ---------------------------------------------------------------- charts (matplotlib, Agg)

def plotted_error(value, metric):
    """What a log axis shows: the error itself, or 1 - SSIM (SSIM is a similarity)."""
    if value is None:
        return None
    return value if METRICS[metric][2] else 1.0 - value


def axis_label(metric):
    return METRICS[metric][1] if METRICS[metric][2] else "1 \u2212 SSIM"


def save_chart(fig, charts, stem):
    svg, png = os.path.join(charts, stem + ".svg"), os.path.join(charts, stem + ".png")
    fig.savefig(svg, bbox_inches="tight")
    fig.savefig(png, dpi=110, bbox_inches="tight")
    return svg


def variant_number(scene):
    return {v["id"]: i + 1 for i, v in enumerate(scene["variants"])}


def ladder_rungs(scene, metric, material=None):
    """The path tracer's rungs as (seconds, plotted error, spp), over the objects or one material."""
    key = METRICS[metric][0]
    rungs = []
    for step in scene.get("convergence", []):
        errors = step if material is None else (step.get("per_material") or {}).get(material, {})
        rungs.append((step["seconds"], plotted_error(errors.get(key), metric), step["spp"]))
    return [(x, y, spp) for x, y, spp in rungs if x > 0 and y is not None and y > 0]


def plot_ladder(ax, rungs, label, suffix, markersize, fontsize):
    """The rungs as a dotted line, each labelled with its spp."""
    if not rungs:
        return
    ax.plot([r[0] for r in rungs], [r[1] for r in rungs], color="#555", linestyle=":", marker="s",
            markersize=markersize, zorder=2, label=label)
    for x, y, spp in rungs:
        ax.annotate(f"{spp}{suffix}", (x, y), xytext=(4, 3), textcoords="offset points", fontsize=fontsize,
                    color="#555", zorder=4)


def scatter_chart(plt, scene, budget, charts, x_key, stem, x_label, title, symlog):
    """Error against a time, every variant a numbered point (the legend names it), the front, the budget."""
    metric = budget["metric"]
    numbers = variant_number(scene)
    # the legend goes under the plot, one line a variant, so that the plot keeps the full width
    fig, ax = plt.subplots(figsize=(10.5, 4.6 + 0.15 * (len(scene["variants"]) + 2)))
    left_out, shown = [], []
    for v in scene["variants"]:
        x = v[x_key]
        y = plotted_error(metric_value(v["error"]["overall"], metric), metric)
        if y is None:
            note = v["error"]["overall"].get(METRICS[metric][0] + "_note", "no value")
            left_out.append(f"{numbers[v['id']]} ({note})")
            continue
        if y <= 0 or (x <= 0 and not symlog):
            left_out.append(f"{numbers[v['id']]} (zero, off a log axis)")
            continue
        shown.append((v, x, y))
    for v, x, y in shown:
        colour = GROUP_COLOURS.get(v["group"], OTHER_COLOUR)
        ax.scatter([x], [y], s=46 if v["pareto"] else 28, color=colour, edgecolors="black" if v["pareto"] else "none",
                   zorder=3, label=f"{numbers[v['id']]}  {v['label']}")
        ax.annotate(str(numbers[v["id"]]), (x, y), xytext=(4, 3), textcoords="offset points", fontsize=8,
                    zorder=4)
    if x_key == "frame_seconds":
        front = sorted((x, y) for v, x, y in shown if v["pareto"])
        if front:
            xs, ys = [front[0][0]], [front[0][1]]
            for x, y in front[1:]:  # a staircase: what the next cheapest variant buys
                xs += [x, x]
                ys += [ys[-1], y]
            ax.plot(xs, ys, color="black", linewidth=1.2, zorder=2, label="Pareto front")
        # the top of the ladder: the path tracer itself, one rung a render of so many spp
        plot_ladder(ax, ladder_rungs(scene, metric), "the path tracer itself (a render of N spp per frame)",
                    " spp", 4, 7)
    line = plotted_error(budget["value"], metric)
    if line > 0:
        ax.axhline(line, color="#c00000", linestyle="--", linewidth=1.2, zorder=1,
                   label=f"budget: {METRICS[metric][1]} {budget_op(metric)} "
                         f"{budget['value']:g}")
    ax.set_yscale("log")
    if symlog:
        positive = [x for _, x, _ in shown if x > 0]
        ax.set_xscale("symlog", linthresh=min(positive) / 2 if positive else 1e-4)
        ax.set_xlim(left=0)
    else:
        ax.set_xscale("log")
    ax.set_xlabel(x_label)
    ax.set_ylabel(axis_label(metric))
    ax.set_title(title, fontsize=11)
    ax.grid(True, which="both", alpha=0.25)
    handles, labels = ax.get_legend_handles_labels()
    if handles:
        ax.legend(handles, labels, fontsize=7.5, loc="upper left", bbox_to_anchor=(0.0, -0.11), frameon=False,
                  title="not plotted: " + "; ".join(left_out) if left_out else None, title_fontsize=7.5,
                  alignment="left")
    fig.subplots_adjust(top=1 - 0.45 / fig.get_figheight(), bottom=1 - 4.1 / fig.get_figheight())
    path = save_chart(fig, charts, stem)
    plt.close(fig)
    return path


def material_ladder_chart(plt, scene, budget, charts, stem):
    """Per material: its error against the per-frame time, every variant a point and the path
    tracer's rungs a labelled line, the budget across: the ladder of models for that material."""
    materials = [m["name"] for m in scene["materials"]]
    metric = budget["metric"]
    key = METRICS[metric][0]
    if not materials:
        return None
    columns = min(3, len(materials))
    rows = (len(materials) + columns - 1) // columns
    fig, axes = plt.subplots(rows, columns, figsize=(4.1 * columns, 3.3 * rows), squeeze=False)
    for ax, name in zip(axes.flat, materials):
        points = [(v["frame_seconds"], plotted_error((v["error"]["per_material"].get(name) or {}).get(key), metric))
                  for v in scene["variants"]]
        points = [(x, y) for x, y in points if x > 0 and y is not None and y > 0]
        if points:
            ax.scatter([p[0] for p in points], [p[1] for p in points], s=14, color="#1f77b4", zorder=3,
                       label="the variants")
        rungs = ladder_rungs(scene, metric, name)
        plot_ladder(ax, rungs, "the path tracer", "", 3, 6.5)
        line = plotted_error(budget["value"], metric)
        if line > 0:
            ax.axhline(line, color="#c00000", linestyle="--", linewidth=1, label="budget")
        if points or rungs:
            ax.set_xscale("log")
            ax.set_yscale("log")
        ax.set_title(name, fontsize=9)
        ax.tick_params(labelsize=7)
        ax.grid(True, which="both", alpha=0.25)
    for ax in list(axes.flat)[len(materials):]:
        ax.axis("off")
    axes[0][0].legend(fontsize=7)
    fig.supxlabel("per-frame time (s; the path tracer's rungs labelled with their spp)", fontsize=9)
    fig.supylabel(axis_label(metric), fontsize=9)
    fig.suptitle(f"{scene['name']}: each material's ladder of models", fontsize=11)
    fig.tight_layout()
    path = save_chart(fig, charts, stem)
    plt.close(fig)
    return path


def convergence_chart(plt, scene, charts, stem):
    ladder = scene["convergence"]
    ref = scene["reference"]
    fig, axes = plt.subplots(1, 2, figsize=(9.6, 3.8))
    for ax, key, label in ((axes[0], "seconds", "render time (s)"), (axes[1], "spp", "samples per pixel")):
        for metric, colour, name in (("relmse", "#1f77b4", "relMSE"), ("flip_mean", "#d62728", "HDR-FLIP mean")):
            points = [(step[key], step[metric]) for step in ladder
                      if step[metric] is not None and step[metric] > 0 and step[key] > 0]
            if points:
                ax.plot([p[0] for p in points], [p[1] for p in points], marker="o", color=colour, label=name)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel(label)
        ax.set_ylabel("error against the reference")
        ax.grid(True, which="both", alpha=0.25)
    total_spp = ref["spp_per_half"] * ref["halves"]
    axes[1].axvline(total_spp, color="black", linestyle=":", linewidth=1, label=f"the reference: {total_spp:g} spp")
    axes[0].axvline(ref["seconds"], color="black", linestyle=":", linewidth=1,
                    label=f"the reference: {fmt_seconds(ref['seconds'])}")
    for ax in axes:
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=8)
    fig.suptitle(f"{scene['name']}: the path tracer's convergence (ladder against the reference)", fontsize=11)
    fig.tight_layout()
    path = save_chart(fig, charts, stem)
    plt.close(fig)
    return path


def decomposition_chart(plt, scene, charts, stem):
    """A panel per material, each on its own scale (a glass error of 1 would flatten a floor's 0.03):
    the parts stacked (negative ones below zero), the rest as its own bar, the total."""
    rows = scene["decomposition"]
    if not rows:
        return None
    part_names = []
    for d in rows:
        for p in d["parts"]:
            if p["name"] not in part_names:
                part_names.append(p["name"])
    cmap = plt.get_cmap("tab10")
    colours = {name: cmap(i % 10) for i, name in enumerate(part_names)}
    fig, axes = plt.subplots(1, len(rows), figsize=(max(4.0, 2.1 * len(rows)) + 2.6, 3.8), squeeze=False)
    handles = {}
    for ax, d in zip(axes[0], rows):
        up = down = 0.0
        for p in d["parts"]:
            value = p["value"]
            if value is None:
                continue
            bar = ax.bar(0, value, 0.8, bottom=up if value >= 0 else down, color=colours[p["name"]],
                         edgecolor="white", linewidth=0.5)
            handles.setdefault(p["name"], bar)
            if value >= 0:
                up += value
            else:
                down += value
        if d["unexplained"] is not None:
            handles.setdefault("cross terms (total \u2212 the parts' relMSEs)",
                               ax.bar(1, d["unexplained"], 0.8, color="#bbbbbb", hatch="//", edgecolor="#555555"))
        if d["total"] is not None:
            handles.setdefault("total", ax.bar(2, d["total"], 0.8, color="none", edgecolor="black", linewidth=1.2))
        ax.axhline(0, color="black", linewidth=0.8)
        ax.set_xticks([0, 1, 2])
        ax.set_xticklabels(["parts", "cross", "total"], fontsize=8)
        ax.set_title(f"{d['material']} ({d.get('type', '')})", fontsize=9)
        ax.tick_params(axis="y", labelsize=8)
        ax.grid(True, axis="y", alpha=0.25)
    axes[0][0].set_ylabel(f"{rows[0].get('metric', 'relmse')} (noise removed)")
    fig.suptitle(f"{scene['name']}: the error taken apart, per material (each on its own scale)", fontsize=11)
    fig.legend(list(handles.values()), list(handles.keys()), fontsize=8, loc="upper left",
               bbox_to_anchor=(1.0, 0.9), frameon=False)
    fig.tight_layout()
    path = save_chart(fig, charts, stem)
    plt.close(fig)
    return path


def make_charts(folder, results):
    import matplotlib
    matplotlib.use("Agg")
    matplotlib.rcParams["svg.fonttype"] = "path"  # glyphs as outlines: no font needed to view it
    matplotlib.rcParams["svg.hashsalt"] = "iblab"  # the same SVG bytes on every run
    import matplotlib.pyplot as plt

    charts = os.path.join(folder, "charts")
    os.makedirs(charts, exist_ok=True)
    budget = results["budget"]
    made = {}
    for s in results["scenes"]:
        name = s["name"]
        made[name] = {
            "frame": scatter_chart(plt, s, budget, charts, "frame_seconds", f"{name}_frame_error",
                                   "per-frame time (s): a trick's shading (median of repeats), the path tracer's render",
                                   f"{name}: per-frame time against error (ringed: on the Pareto front)",
                                   symlog=False),
            "precompute": scatter_chart(plt, s, budget, charts, "precompute_seconds", f"{name}_precompute_error",
                                        "precomputation time (s; linear near 0)",
                                        f"{name}: precomputation time against error", symlog=True),
            "convergence": convergence_chart(plt, s, charts, f"{name}_convergence"),
            "materials": material_ladder_chart(plt, s, budget, charts, f"{name}_material_ladders"),
            "decomposition": decomposition_chart(plt, s, charts, f"{name}_decomposition"),
        }
    return made


# ---------------------------------------------------------------- the page

def data_uri(path):
    ext = os.path.splitext(path)[1].lower()
    mime = {".png": "image/png", ".svg": "image/svg+xml", ".jpg": "image/jpeg", ".jpeg": "image/jpeg"}.get(ext)
    if mime is None:
        raise ReportError(f"{path}: not an image the page can inline (png, svg, jpg)")
    with open(path, "rb") as f:
        return f"data:{mime};base64,{base64.b64encode(f.read()).decode('ascii')}"


def esc(text):
    return html.escape(str(text), quote=True)


def cell(value, note=None, kind="number", digits=3):
    """A table cell with its sort key; a null shows its note."""
    if value is None:
        return f'<td class="na" data-sort="">n/a<div class="note">{esc(note or "no value")}</div></td>'
    shown = {"seconds": fmt_seconds, "bytes": fmt_bytes}.get(kind, lambda x: fmt_number(x, digits))(value)
    sort = (1 if value else 0) if isinstance(value, bool) else value
    return f'<td data-sort="{sort!r}">{esc(shown)}</td>'


def text_cell(text):
    return f'<td class="t" data-sort="{esc(text)}">{esc(text)}</td>'


def header(names):
    return "<thead><tr>" + "".join(f'<th title="click to sort">{esc(n)}</th>' for n in names) + "</tr></thead>"


def error_cells(errors):
    return "".join(cell(errors.get(key), errors.get(key + "_note")) for key in ("relmse", "flip_mean", "flip_p95", "ssim"))


def variants_table(scene, budget):
    numbers = variant_number(scene)
    metric_key = METRICS[budget["metric"]][0]
    rows = []
    for v in scene["variants"]:
        overall = v["error"]["overall"]
        gpu = v.get("gpu_cost") or {}
        ok = within_budget(overall.get(metric_key), budget)
        budget_cell = (cell(None, overall.get(metric_key + "_note")) if ok is None
                       else f'<td data-sort="{int(ok)}" class="{"yes" if ok else "no"}">{"yes" if ok else "no"}</td>')
        rows.append(
            f'<tr id="row-{esc(scene["name"])}-{esc(v["id"])}">' + cell(numbers[v["id"]])
            + f'<td class="t label" data-sort="{esc(v["label"])}">{esc(v["label"])}</td>'
            + text_cell(v["group"]) + cell(v["precompute_seconds"], kind="seconds")
            + cell(v["frame_seconds"], kind="seconds") + cell(v.get("frame_seconds_repeats"), "not given")
            + cell(gpu.get("total"), "not given") + cell(v.get("precompute_bytes"), "not given", kind="bytes")
            + error_cells(overall)
            + (cell(overall.get("relmse_floor"), overall.get("relmse_floor_note") or "no noise floor given"))
            + budget_cell + f'<td data-sort="{int(v["pareto"])}">{"yes" if v["pareto"] else ""}</td>' + "</tr>")
    names = ["#", "variant", "group", "precompute", "per frame", "repeats", "GPU work / px", "precomputed bytes",
             "relMSE", "FLIP mean", "FLIP p95", "SSIM", "relMSE floor", "in budget", "Pareto"]
    return f'<div class="scroll"><table class="sortable">{header(names)}<tbody>{"".join(rows)}</tbody></table></div>'


def gpu_table(scene):
    keys = []
    for v in scene["variants"]:
        for k in (v.get("gpu_cost") or {}):
            if k not in keys and k != "total":
                keys.append(k)
    if not keys:
        return ""
    numbers = variant_number(scene)
    rows = "".join(
        "<tr>" + cell(numbers[v["id"]]) + text_cell(v["label"])
        + "".join(cell((v.get("gpu_cost") or {}).get(k), "not given") for k in keys + ["total"]) + "</tr>"
        for v in scene["variants"])
    return ('<details><summary>The work per pixel as a GPU would do it (means over pixels)</summary>'
            f'<table class="sortable">{header(["#", "variant"] + [k.replace("_", " ") for k in keys] + ["total"])}'
            f"<tbody>{rows}</tbody></table></details>")


def per_material_table(scene):
    mats = [m["name"] for m in scene["materials"]]
    for v in scene["variants"]:
        for m in v["error"].get("per_material", {}):
            if m not in mats:
                mats.append(m)
    if not mats:
        return ""
    numbers = variant_number(scene)
    rows = []
    for v in scene["variants"]:
        per = v["error"].get("per_material", {})
        for m in mats:
            if m in per:
                rows.append("<tr>" + cell(numbers[v["id"]]) + text_cell(v["label"]) + text_cell(m)
                            + error_cells(per[m]) + "</tr>")
    if not rows:
        return ""
    return ("<details><summary>Errors per material</summary>"
            f'<table class="sortable">{header(["#", "variant", "material", "relMSE", "FLIP mean", "FLIP p95", "SSIM"])}'
            f'<tbody>{"".join(rows)}</tbody></table></details>')


def recommendation_block(scene, budget):
    rec = scene["recommendation"]
    overall = rec["overall"]
    by_id = {v["id"]: v for v in scene["variants"]}
    metric_name = METRICS[budget["metric"]][1]
    parts = []
    traced = overall.get("path_tracer") or {}
    if rec.get("below_noise"):
        parts.append(f'<p class="verdict bad">Not judged: {esc(rec["below_noise"])}</p>')
    elif overall["within_budget"]:
        parts.append(f'<p class="verdict ok">Use: {esc(overall["sentence"])}</p>')
    elif traced.get("within_budget"):
        parts.append(f'<p class="verdict bad">No real-time trick meets the budget ({esc(metric_name)} '
                     f'{budget_op(budget["metric"])} {budget["value"]:g}); the path tracer does from '
                     f'{traced["spp"]} spp, at {traced["seconds"]:.3g} s per frame on this CPU.</p>')
        parts.append(f'<p>{esc(overall["sentence"])}</p>')
    else:
        closest = rec.get("closest") or overall.get("variant")
        name = by_id[closest]["label"] if closest in by_id else "none"
        parts.append(f'<p class="verdict bad">Nothing meets the budget ({esc(metric_name)} '
                     f'{budget_op(budget["metric"])} {budget["value"]:g}).</p>')
        if overall["sentence"]:
            parts.append(f'<p>{esc(overall["sentence"])}</p>')
        if name.lower() not in overall["sentence"].lower():
            parts.append(f"<p>The closest: {esc(name)}.</p>")
    not_needed = rec.get("not_needed") or []
    if not_needed:
        parts.append("<p><b>Not needed here:</b></p><ul>" + "".join(f"<li>{esc(n)}</li>" for n in not_needed) + "</ul>")
    per = rec.get("per_material") or {}
    if per:
        items = []
        for mat, r in per.items():
            mat_traced = r.get("path_tracer") or {}
            mark = ("within budget" if r.get("within_budget")
                    else f"the path tracer from {mat_traced['spp']} spp" if mat_traced.get("within_budget")
                    else "not judged" if rec.get("below_noise")
                    else "not within budget")
            items.append(f"<li><b>{esc(mat)}</b>: {esc(r.get('sentence', ''))} <span class=\"dim\">({mark})</span></li>")
        parts.append("<p><b>Per material:</b></p><ul>" + "".join(items) + "</ul>")
    return '<div class="recommendation">' + "".join(parts) + "</div>"


def reference_block(scene, folder):
    ref = scene["reference"]
    noise = ref.get("noise")
    target, budget_s = ref.get("noise_target"), ref.get("time_budget")
    if noise is None:
        quality = f"noise: n/a ({esc(ref.get('noise_note', ''))})"
    else:
        quality = f"noise {fmt_number(noise)} (relative standard error, median over object pixels)"
    if target is not None:
        met = noise is not None and noise <= target
        quality += f", target {fmt_number(target)}: {'met' if met else '<b>not met</b>'}"
    if budget_s is not None:
        quality += f", time budget {fmt_seconds(budget_s)}"
    source = ref.get("source") or {"kind": "study"}
    if source.get("kind") == "farm":
        halves = ", ".join(f"<code>{esc(os.path.basename(h))}</code>" for h in source.get("halves", []))
        origin = (f"the halves rendered by the farm of <code>{esc(source.get('plan', ''))}</code> ({halves}; "
                  f"their rendering time, summed over the shards), the direct render and the ladder here")
    else:
        origin = "rendered by this study"
    cached = (f"from the cache (made by an earlier study of the same scene files and options: {origin})"
              if ref["cached"] else origin)
    key = ref.get("cache_key")
    direct = ref.get("direct") or {}
    lines = [
        f"<li>{esc(ref.get('integrator', 'path'))} integrator, {ref['halves']:g} independent halves of "
        f"{ref['spp_per_half']:g} spp each, {fmt_seconds(ref['seconds'])}</li>",
        f"<li>{quality}</li>",
        f"<li>{cached}{f' (key <code>{esc(key[:16])}</code>)' if key else ''}</li>",
    ]
    if direct:
        lines.append(f"<li>direct-lighting render with its layers: {fmt_number(direct.get('spp'))} spp, "
                     f"{fmt_seconds(direct.get('seconds'))}</li>")
    figs = []
    for key, caption in (("reference", "the ground truth (path)"), ("direct", "direct lighting only")):
        path = ref["images"].get(key)
        if path:
            figs.append(f'<figure><img alt="{esc(caption)}" src="{data_uri(check_image(folder, path, key))}">'
                        f"<figcaption>{esc(caption)}</figcaption></figure>")
    return "<ul>" + "".join(lines) + "</ul>" + f'<div class="figs">{"".join(figs)}</div>'


def viewer_block(scene, folder):
    """One slider viewer per scene (pick the variant), and every variant's image and error map below."""
    sid = esc(scene["name"])
    ref_uri = data_uri(check_image(folder, scene["reference"]["images"]["reference"], "reference"))
    numbers = variant_number(scene)
    options = "".join(f'<option value="{i}">{numbers[v["id"]]}. {esc(v["label"])}</option>'
                      for i, v in enumerate(scene["variants"]))
    w, h = scene["film"]["width"], scene["film"]["height"]
    gallery = []
    for i, v in enumerate(scene["variants"]):
        image = data_uri(check_image(folder, v["images"]["image"], "image"))
        error = data_uri(check_image(folder, v["images"]["error_map"], "error map"))
        gallery.append(
            f'<div class="tile" data-index="{i}" title="show in the slider">'
            f'<img class="variant-image" alt="{esc(v["label"])}" src="{image}">'
            f'<img class="variant-error" alt="error map of {esc(v["label"])}" src="{error}">'
            f'<div class="caption">{numbers[v["id"]]}. {esc(v["label"])}</div></div>')
    return f"""
<div class="viewer" data-scene="{sid}">
  <label>variant <select class="pick">{options}</select></label>
  <span class="dim">drag the slider: left of the line the ground truth, right of it the variant</span>
  <div class="pair">
    <div class="compare">
      <img class="under" alt="the variant" width="{w}" height="{h}">
      <div class="over"><img alt="the ground truth" src="{ref_uri}"></div>
      <div class="split"></div>
      <span class="tag left">ground truth</span><span class="tag right">variant</span>
    </div>
    <div class="errmap"><img class="err" alt="its error map"><div class="dim">its error map</div></div>
  </div>
  <input class="slider" type="range" min="0" max="100" value="50" aria-label="split position">
</div>
<h3>Every variant and its error map</h3>
<div class="gallery">{"".join(gallery)}</div>"""


def decomposition_table(scene):
    rows = []
    for d in scene["decomposition"]:
        known = [p["value"] for p in d["parts"] if p["value"] is not None]
        signed = [p.get("signed_mean") for p in d["parts"] if p.get("signed_mean") is not None]
        for p in d["parts"]:
            rows.append("<tr>" + text_cell(d["material"]) + text_cell(p["name"]) + cell(p["value"], p.get("value_note"))
                        + cell(p.get("signed_mean"), "not given") + text_cell(p.get("description", "")) + "</tr>")
        rows.append('<tr class="sum">' + text_cell(d["material"]) + text_cell("sum of the parts")
                    + cell(sum(known) if known else None, "no part has a value")
                    + cell(sum(signed) if signed else None, "not given") + text_cell("") + "</tr>")
        rows.append('<tr class="sum">' + text_cell(d["material"]) + text_cell("total")
                    + cell(d["total"], d.get("total_note")) + cell(d.get("signed_total"), "not given")
                    + text_cell("the best per-pixel variant's error; the signed means add up to it") + "</tr>")
        rows.append('<tr class="sum">' + text_cell(d["material"]) + text_cell("cross terms")
                    + cell(d["unexplained"], d.get("unexplained_note")) + text_cell("")
                    + text_cell("total \u2212 sum of the parts' relMSEs (negative: the parts cancel)") + "</tr>")
    if not rows:
        return "<p>No decomposition for this scene.</p>"
    metric = scene["decomposition"][0].get("metric", "relmse")
    notes = "".join(f"<p><b>{esc(d['material'])}</b>: {esc(d['cancellation'])}.</p>"
                    for d in scene["decomposition"] if d.get("cancellation"))
    intro = ("<p>Each material's error as a chain of images from the variant to the reference, one "
             "approximation removed at each step: the steps' signed means (of d / \u221a(R\u00b2 + 0.01)) add up "
             "exactly to the total's; their relMSEs do not (the cross terms).</p>")
    return (intro + notes + f'<table class="sortable">{header(["material", "step", metric, "signed mean", "what it is"])}'
            f'<tbody>{"".join(rows)}</tbody></table>')


def convergence_table(scene):
    rows = "".join("<tr>" + cell(s["spp"]) + cell(s["seconds"], kind="seconds") + cell(s["relmse"], s.get("relmse_note"))
                   + cell(s["flip_mean"], s.get("flip_mean_note")) + "</tr>" for s in scene["convergence"])
    return (f'<table class="sortable">{header(["spp", "time", "relMSE", "FLIP mean"])}<tbody>{rows}</tbody></table>')


def fits_block(scene):
    fits = scene.get("fits") or {}
    out = []
    fresnel = fits.get("fresnel")
    if fresnel:
        out.append("<h3>Schlick fitted to the scene's glass</h3><p>"
                   f"eta {fmt_number(fresnel.get('eta'), 4)}, power {fmt_number(fresnel.get('power'), 4)}: "
                   f"RMS {fmt_number(fresnel.get('rms_before'))} \u2192 {fmt_number(fresnel.get('rms_after'))}</p>")
    ao = fits.get("ao_bounce")
    if ao:
        pub, fit = ao.get("published") or {}, ao.get("fitted") or {}
        sigma = ao.get("sigma") or {}
        keys = ["a_rho", "a_0", "b_rho", "b_0", "c_rho", "c_0"]
        rows = "".join(f'<tr><td class="t">{coefficient_name(k)}</td>{cell(pub.get(k), digits=5)}'
                       f"{cell(fit.get(k), fit.get(k + '_note') or 'not fitted', digits=5)}"
                       f"{cell(sigma.get(k), sigma.get(k + '_note') or 'not given', digits=2)}</tr>" for k in keys)
        rows += (f'<tr><td class="t">RMS of AO\u2032</td>{cell(ao.get("rms_published"), "not given")}'
                 f'{cell(ao.get("rms_fitted"), "not given")}<td></td></tr>')
        columns = header(["coefficient", "published", "fitted", "formal \u03c3 of the fit"])
        out.append("<h3>GTAO multi-bounce: the paper's cubic refitted to this scene</h3>"
                   f"<p>{esc(ao.get('verdict', ''))} ({fmt_number(ao.get('samples'))} samples)</p>"
                   f"<table>{columns}<tbody>{rows}</tbody></table>")
    return "".join(out)


def scene_section(results, scene, charts, budget, folder):
    sid = esc(scene["name"])
    chart = charts[scene["name"]]

    def fig(key, alt):
        if not chart.get(key):
            return ""
        return f'<figure class="chart"><img alt="{esc(alt)}" src="{data_uri(chart[key])}"></figure>'

    materials = ", ".join(f"{m['name']} ({m['type']}, {fmt_number(m.get('pixels'))} px)" for m in scene["materials"])
    return f"""
<section id="scene-{sid}">
<h2>{sid} <span class="dim">{esc(scene.get("card", ""))}, {scene["film"]["width"]:g} \u00d7 {scene["film"]["height"]:g}</span></h2>
{recommendation_block(scene, budget)}
<p class="dim">materials: {esc(materials) or "none"}</p>
<h3>Speed against accuracy</h3>
{fig("frame", "per-frame time against error")}
{fig("materials", "each material's error against per-frame time, the path tracer's rungs beside the variants")}
{fig("precompute", "precomputation time against error")}
<h3>The variants</h3>
<p class="dim">Click a column header to sort. Times are this CPU's; the GPU work per pixel does not depend on it.</p>
{variants_table(scene, budget)}
{gpu_table(scene)}
{per_material_table(scene)}
<h3>Ground truth and variants, side by side</h3>
{viewer_block(scene, folder)}
<h3>The error taken apart</h3>
{fig("decomposition", "the decomposition as stacked bars")}
{decomposition_table(scene)}
<h3>The reference</h3>
{reference_block(scene, folder)}
{fig("convergence", "the ground truth's convergence")}
{convergence_table(scene)}
{fits_block(scene)}
{scene_sweeps_block(results, scene)}
</section>"""


def sweeps_for(results, scene_name):
    """The study's sweeps that name this scene, with why."""
    out = []
    for sw in results.get("sweeps", []):
        for f in sw["for"]:
            if f["scene"] == scene_name:
                out.append((sw, f["why"]))
    return out


def sweep_anchor(sw):
    return "sweep-" + esc(sw["sweep"] + ("-" + os.path.splitext(os.path.basename(sw["environment"]))[0]
                                         if sw.get("environment") else ""))


def scene_sweeps_block(results, scene):
    rows = sweeps_for(results, scene["name"])
    if not rows:
        return ""
    items = "".join(f'<li><a href="#{sweep_anchor(sw)}">{esc(sw["sweep"])}</a>: {esc(why)}</li>' for sw, why in rows)
    return f"<h3>Where the tricks break</h3><p>The stability sweeps this scene's materials call for:</p><ul>{items}</ul>"


def sweeps_section(results, folder):
    sweeps = results.get("sweeps", [])
    if not sweeps:
        return ""
    out = ['<section id="sweeps"><h2>Stability sweeps: where each trick breaks</h2>'
           '<p class="dim">Each sweep varies the one quantity that breaks a method and measures every method '
           "against the exact formula or the ground truth along it (iblab sweep; the numbers are in results.json, "
           "the full curves in <code>iblab sweep NAME -o DIR</code>'s own results).</p>"]
    for sw in sweeps:
        env = sw.get("environment")
        where = f" under {esc(os.path.basename(env))}" if env else ""
        scenes = ", ".join(esc(f["scene"]) for f in sw["for"])
        size = "quick size" if sw.get("quick") else "full size"
        crossings = []
        for c in sw.get("crossings", []):
            at = c.get("first_exceeds_at")
            crossings.append("<tr>" + "".join(f"<td>{esc(x)}</td>" for x in (
                c.get("method", ""), c.get("condition", ""), f"{c.get('metric', '')} > {fmt_number(c.get('threshold'))}",
                "never" if at is None else fmt_number(at))) + "</tr>")
        table = (f"<table><thead><tr><th>method</th><th>condition</th><th>threshold</th><th>first exceeded at</th>"
                 f"</tr></thead><tbody>{''.join(crossings)}</tbody></table>" if crossings else "")
        figs = "".join(
            f'<figure class="chart"><img alt="{esc(name)}" src="{data_uri(check_image(folder, path, name))}"></figure>'
            for name, path in sw["images"].items())
        out.append(f'<article id="{sweep_anchor(sw)}"><h3>{esc(sw["sweep"])}{where}</h3>'
                   f'<p class="dim">for {scenes}; swept: {esc(sw.get("swept", ""))}; {size}, '
                   f'{fmt_seconds(sw.get("seconds"))}</p><p>{esc(sw["summary"])}</p>{table}'
                   f'<div class="sweep-charts">{figs}</div></article>')
    out.append("</section>")
    return "".join(out)


def summary_table(results):
    budget = results["budget"]
    rows = []
    for s in results["scenes"]:
        rec = s["recommendation"]
        overall = rec["overall"]
        by_id = {v["id"]: v for v in s["variants"]}
        chosen = overall.get("variant") if overall["within_budget"] else rec.get("closest")
        v = by_id.get(chosen)
        value = metric_value(v["error"]["overall"], budget["metric"]) if v else None
        traced = overall.get("path_tracer") or {}
        verdict = ("yes" if overall["within_budget"]
                   else "not judged (below the reference's noise)" if rec.get("below_noise")
                   else f"no trick (the closest); the path tracer from {traced['spp']} spp" if traced.get("within_budget")
                   else "no (the closest)")
        rows.append("<tr>" + f'<td data-sort="{esc(s["name"])}"><a href="#scene-{esc(s["name"])}">{esc(s["name"])}</a></td>'
                    + text_cell(v["label"] if v else "none")
                    + f'<td data-sort="{int(overall["within_budget"])}" class="{"yes" if overall["within_budget"] else "no"}">'
                      f'{esc(verdict)}</td>'
                    + cell(value, "no value") + cell(v["frame_seconds"] if v else None, "no variant", kind="seconds")
                    + cell(len(s["variants"])) + cell(s["reference"]["seconds"], kind="seconds") + "</tr>")
    names = ["scene", "recommended", "within budget", METRICS[budget["metric"]][1], "per frame", "variants",
             "reference time"]
    return f'<table class="sortable">{header(names)}<tbody>{"".join(rows)}</tbody></table>'


CSS = """
body { font-family: system-ui, -apple-system, "Segoe UI", "DejaVu Sans", sans-serif; margin: 0; color: #222;
       background: #fafafa; line-height: 1.4; }
main { max-width: 1320px; margin: 0 auto; padding: 16px 24px 48px; }
header.top { background: #20232a; color: #eee; padding: 14px 24px; }
header.top h1 { margin: 0; font-size: 22px; }
header.top .dim { color: #aab; }
h2 { border-bottom: 2px solid #ccc; padding-bottom: 4px; margin-top: 36px; }
h3 { margin-top: 26px; }
.dim { color: #777; font-size: 0.9em; font-weight: normal; }
.recommendation { background: #fff; border-left: 6px solid #2a7; padding: 8px 16px; box-shadow: 0 1px 3px #0002; }
.recommendation .verdict { font-size: 1.15em; font-weight: 600; }
.verdict.bad { color: #a22; }
.recommendation:has(.bad) { border-left-color: #c33; }
table { border-collapse: collapse; margin: 8px 0; font-size: 13px; background: #fff; }
th, td { border: 1px solid #ddd; padding: 3px 6px; text-align: right; vertical-align: top; }
td.t { text-align: left; } td.label { min-width: 200px; } td:not(.t) { white-space: nowrap; }
td .note { white-space: normal; min-width: 90px; }
th { background: #eef; cursor: pointer; text-align: left; user-select: none; position: sticky; top: 0; }
th.asc::after { content: " \\25B2"; } th.desc::after { content: " \\25BC"; }
td.na { color: #999; } td .note { font-size: 10px; color: #a60; max-width: 160px; text-align: left; }
td.yes { color: #070; } td.no { color: #a00; }
tr.sum td { background: #f4f4f4; }
tr.sum td:nth-child(2) { font-style: italic; }
.scroll { overflow-x: auto; }
figure { margin: 8px 0; } figure.chart img { max-width: 100%; background: #fff; }
.sweep-charts { display: flex; flex-wrap: wrap; gap: 8px; } .sweep-charts figure { flex: 0 1 calc(50% - 8px); margin: 0; }
.figs { display: flex; gap: 12px; flex-wrap: wrap; } .figs img { width: 320px; max-width: 100%; display: block; }
figcaption { font-size: 12px; color: #555; }
.viewer { background: #fff; padding: 10px; box-shadow: 0 1px 3px #0002; }
.pair { display: flex; gap: 12px; align-items: flex-start; margin-top: 8px; flex-wrap: wrap; }
.compare { position: relative; width: 560px; max-width: 100%; overflow: hidden; background: #000; }
.compare img.under { display: block; width: 100%; height: auto; }
.compare .over img { position: absolute; top: 0; left: 0; height: 100%; display: block; max-width: none; }
.compare .over { position: absolute; top: 0; left: 0; height: 100%; width: 50%; overflow: hidden; }
.compare .split { position: absolute; top: 0; bottom: 0; left: 50%; width: 2px; background: #fff; }
.compare .tag { position: absolute; bottom: 4px; font-size: 11px; color: #fff; background: #0008; padding: 1px 4px; }
.tag.left { left: 4px; } .tag.right { right: 4px; }
.errmap img { max-width: 460px; min-width: 280px; display: block; }
.slider { width: 560px; max-width: 100%; }
.gallery { display: grid; grid-template-columns: repeat(auto-fill, minmax(250px, 1fr)); gap: 10px; }
.tile { background: #fff; padding: 6px; box-shadow: 0 1px 2px #0002; cursor: pointer; }
.tile:hover { outline: 2px solid #48f; }
.tile img { width: 49%; display: inline-block; vertical-align: top; }
.tile .caption { font-size: 12px; }
details { margin: 8px 0; } summary { cursor: pointer; color: #335; }
footer { color: #888; font-size: 12px; margin-top: 40px; }
"""

JS = r"""
(function () {
  var errors = [];
  window.onerror = function (message, source, line) { errors.push(message + " (line " + line + ")"); };
  window.addEventListener("error", function (e) {
    if (e.target && e.target.tagName === "IMG") errors.push("an image did not load: " + (e.target.alt || "?"));
  }, true);

  // sortable tables: a click on a header sorts by its column, again reverses; n/a sorts last
  function sortKey(td) {
    var s = td ? td.getAttribute("data-sort") : "";
    if (s === null) s = td.textContent;
    if (s === "") return null;
    var n = Number(s);
    return isNaN(n) ? s.toLowerCase() : n;
  }
  document.querySelectorAll("table.sortable").forEach(function (table) {
    table.querySelectorAll("th").forEach(function (th, column) {
      th.addEventListener("click", function () {
        var ascending = !th.classList.contains("asc");
        table.querySelectorAll("th").forEach(function (h) { h.classList.remove("asc", "desc"); });
        th.classList.add(ascending ? "asc" : "desc");
        var body = table.tBodies[0];
        var rows = Array.prototype.slice.call(body.rows);
        rows.sort(function (a, b) {
          var x = sortKey(a.cells[column]), y = sortKey(b.cells[column]);
          if (x === null) return y === null ? 0 : 1;
          if (y === null) return -1;
          var c = (typeof x === typeof y) ? (x < y ? -1 : x > y ? 1 : 0) : (typeof x === "number" ? -1 : 1);
          return ascending ? c : -c;
        });
        rows.forEach(function (r) { body.appendChild(r); });
      });
    });
  });

  // the slider viewers: the ground truth over the variant, cut at the slider
  document.querySelectorAll(".viewer").forEach(function (viewer) {
    var gallery = viewer.nextElementSibling.nextElementSibling;
    var tiles = gallery.querySelectorAll(".tile");
    var under = viewer.querySelector("img.under"), err = viewer.querySelector("img.err");
    var over = viewer.querySelector(".over"), split = viewer.querySelector(".split");
    var overImg = over.querySelector("img"), box = viewer.querySelector(".compare");
    var pick = viewer.querySelector(".pick"), slider = viewer.querySelector(".slider");
    function show(i) {
      var tile = tiles[i];
      under.src = tile.querySelector(".variant-image").src;
      err.src = tile.querySelector(".variant-error").src;
      pick.value = String(i);
    }
    function cut() {
      over.style.width = slider.value + "%";
      split.style.left = slider.value + "%";
      overImg.style.width = box.clientWidth + "px";
    }
    pick.addEventListener("change", function () { show(parseInt(pick.value, 10)); });
    slider.addEventListener("input", cut);
    window.addEventListener("resize", cut);
    tiles.forEach(function (tile) {
      tile.addEventListener("click", function () {
        show(parseInt(tile.getAttribute("data-index"), 10));
        viewer.scrollIntoView({behavior: "smooth"});
      });
    });
    show(0);
    cut();
  });

  // the page checks itself (the Chromium test reads the result): every image there, no script error
  window.addEventListener("load", function () {
    var broken = [];
    document.querySelectorAll("img").forEach(function (img) {
      if (!img.complete || img.naturalWidth === 0) broken.push(img.alt || img.src.slice(0, 40));
    });
    var problems = errors.concat(broken.map(function (b) { return "broken image: " + b; }));
    // #check-sort (the test's): click the first table's "per frame" header twice, expect the
    // column ascending, then descending
    if (location.hash === "#check-sort") {
      var table = document.querySelector("table.sortable");
      var heads = Array.prototype.slice.call(table.querySelectorAll("th"));
      var column = heads.findIndex(function (h) { return h.textContent === "per frame"; });
      function keys() {
        return Array.prototype.map.call(table.tBodies[0].rows, function (r) { return sortKey(r.cells[column]); });
      }
      function ordered(k, up) {
        for (var i = 1; i < k.length; ++i) if (up ? k[i - 1] > k[i] : k[i - 1] < k[i]) return false;
        return k.length > 1;
      }
      if (column < 0) problems.push("no per-frame column to sort");
      else {
        heads[column].click();
        if (!ordered(keys(), true)) problems.push("sorting ascending failed");
        heads[column].click();
        if (!ordered(keys(), false)) problems.push("sorting descending failed");
      }
    }
    var status = problems.length === 0 ? "ok" : "fail: " + problems.join("; ");
    document.documentElement.setAttribute("data-selfcheck", status);
    var footer = document.getElementById("selfcheck");
    footer.textContent = problems.length === 0
      ? "page check: all " + document.images.length + " images loaded, no script error"
      : "page check failed: " + problems.join("; ");
  });
})();
"""


def page(results, charts, folder):
    budget = results["budget"]
    scenes = results["scenes"]
    metric_name = METRICS[budget["metric"]][1]
    op = budget_op(budget["metric"])
    body = [f"""<header class="top"><h1>iblab study: real-time image-based lighting against the ground truth</h1>
<div class="dim">budget: {esc(metric_name)} {op} {budget["value"]:g} \u00b7 CPU: {esc(results.get("cpu", "not given"))}
\u00b7 iblab {esc(results.get("iblab_version", "?"))} \u00b7 {len(scenes)} scene{"s" if len(scenes) != 1 else ""}</div></header><main>"""]
    if len(scenes) > 1:
        body.append("<h2>Summary</h2>" + summary_table(results))
    toc = " \u00b7 ".join(f'<a href="#scene-{esc(s["name"])}">{esc(s["name"])}</a>' for s in scenes)
    if len(scenes) > 1:
        body.append(f"<p>{toc}</p>")
    for s in scenes:
        body.append(scene_section(results, s, charts, budget, folder))
    body.append(sweeps_section(results, folder))
    body.append('<footer><div id="selfcheck">page check: not run (scripts off?)</div>'
                "<div>Written by study/study_report.py from results.json; every number here is in it. "
                "Errors are against the average of the reference's halves, with its noise floor removed.</div>"
                "</footer></main>")
    title = "iblab study: " + ", ".join(s["name"] for s in scenes)
    return (f'<!DOCTYPE html>\n<html lang="en"><head><meta charset="utf-8">'
            f'<meta name="viewport" content="width=device-width, initial-scale=1">'
            f"<title>{esc(title)}</title><style>{CSS}</style></head><body>"
            + "\n".join(body) + f"<script>{JS}</script></body></html>\n")


def main(argv):
    if len(argv) != 2:
        print("usage: study_report.py DIR (the folder with results.json)", file=sys.stderr)
        return 2
    folder = argv[1]
    results_path = os.path.join(folder, "results.json")
    try:
        results = load_results(folder)
        charts = make_charts(folder, results)
        text = page(results, charts, folder)
        out = os.path.join(folder, "report.html")
        with open(out + ".tmp", "w", encoding="utf-8") as f:
            f.write(text)
        os.replace(out + ".tmp", out)
    except ReportError as e:
        print(f"study_report.py: {results_path}: {e}", file=sys.stderr)
        return 1
    except (KeyError, TypeError, ValueError) as e:  # a field of the wrong shape deeper down
        print(f"study_report.py: {results_path}: malformed results ({type(e).__name__}: {e})", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
