#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
# SPDX-FileCopyrightText: cordem developers
# Draws the report figures (PNG and SVG) and writes report.md and report.html from the manifest that
# `cordem report` prepares; figures whose data is absent are listed as absent, never drawn from nothing.
import csv
import html
import json
import math
import sys
import textwrap
from pathlib import Path

try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.text import Text
except ImportError as error:  # the message names the Debian package, the usual fix
    sys.stderr.write(
        f"cordem report: this python3 cannot import matplotlib ({error}); install python3-matplotlib "
        "or pass --python with an interpreter that has it\n"
    )
    sys.exit(3)

# Every figure is 800 x 500 px (8 x 5 in at 100 dpi): a fixed size, no tight bounding box, so the PNG
# dimensions are part of the format (the tests check them). Each is also written at 300 dpi for print
# (figures/print/), where no text is smaller than MIN_FONT_PT: a referee reads the figure at print size.
WIDTH_IN, HEIGHT_IN, DPI, PRINT_DPI = 8.0, 5.0, 100, 300
MIN_FONT_PT = 8
plt.rcParams.update(
    {
        "font.size": 10,
        "axes.titlesize": 10,
        "axes.labelsize": 10,
        "xtick.labelsize": 9,
        "ytick.labelsize": 9,
        "legend.fontsize": 9,
        "figure.titlesize": 11,
        "axes.grid": True,
        "grid.alpha": 0.3,
        "axes.spines.top": False,
        "axes.spines.right": False,
        "axes.formatter.useoffset": False,  # an offset such as "+9e-1" above an axis reads as a misprint
        "svg.hashsalt": "cordem",  # stable element ids: the same data gives the same SVG
    }
)
GRAIN_COLOURS = ("tab:blue", "tab:orange")
QUANTITIES = (("vx", "VX", "m/s"), ("vy", "VY", "m/s"), ("vz", "VZ", "m/s"), ("wy", "ωY", "rad/s"))


def number(text):
    """A CSV cell as float; empty or malformed cells are NaN (the C++ writers leave undefined values empty)."""
    try:
        return float(text)
    except (TypeError, ValueError):
        return math.nan


def read_csv(path):
    with open(path, newline="") as f:
        lines = [line for line in f if line.strip() and not line.lstrip().startswith("#")]
    return list(csv.DictReader(lines))


def finite(values):
    return [v for v in values if math.isfinite(v)]


def condition_label(angle, speed):
    return f"{angle:g}°, {speed:g} m/s"


def short_condition(angle, speed):
    """A tick label for a condition: '60/0.9' under an axis titled angle (°) / velocity (m/s)."""
    return f"{angle:g}/{speed:g}"


def condition_slug(angle, speed):
    return f"{angle:g}deg_{speed:g}ms".replace(".", "p")


class Report:
    """Collects figures (drawn or absent) and tables, then writes Markdown and HTML."""

    def __init__(self, out):
        self.out = Path(out)
        self.figdir = self.out / "figures"
        (self.figdir / "print").mkdir(parents=True, exist_ok=True)
        self.sections = []  # (title, [items]); item: ("figure", dict) | ("table", dict) | ("text", str)

    def section(self, title):
        self.sections.append((title, []))

    def _add(self, kind, payload):
        self.sections[-1][1].append((kind, payload))

    def text(self, s):
        self._add("text", s)

    def table(self, header, rows):
        self._add("table", {"header": header, "rows": rows})

    def figure(self, name, title, caption, draw):
        """draw(fig) fills a new figure; the PNG (screen and print) and SVG are written under figures/.
        draw may return a note, appended to the caption (what the figure cannot show, e.g. round-off)."""
        # Constrained layout fits the tick labels, legends and titles inside the fixed canvas.
        fig = plt.figure(figsize=(WIDTH_IN, HEIGHT_IN), dpi=DPI, layout="constrained")
        try:
            note = draw(fig)
            fig.suptitle(title)
            small = small_text(fig)
            if small:
                raise RuntimeError(f"figure {name}: text below {MIN_FONT_PT} pt: {small}")
            fig.savefig(self.figdir / f"{name}.png", dpi=DPI, metadata={"Software": None})
            fig.savefig(self.figdir / "print" / f"{name}.png", dpi=PRINT_DPI, metadata={"Software": None})
            fig.savefig(self.figdir / f"{name}.svg", metadata={"Date": None})
        finally:
            plt.close(fig)
        if note:
            caption = f"{caption} {note}"
        self._add("figure", {"name": name, "title": title, "caption": caption, "png": f"figures/{name}.png",
                             "print": f"figures/print/{name}.png", "svg": f"figures/{name}.svg"})

    def absent(self, title, reason):
        self._add("absent", {"title": title, "reason": reason})

    def figures(self):
        return [p for _, items in self.sections for k, p in items if k == "figure"]

    def absents(self):
        return [p for _, items in self.sections for k, p in items if k == "absent"]

    def markdown(self, heading, preface):
        out = [f"# {heading}", ""] + preface + [""]
        for title, items in self.sections:
            out += [f"## {title}", ""]
            for kind, p in items:
                if kind == "text":
                    out += [p, ""]
                elif kind == "table":
                    out.append("| " + " | ".join(p["header"]) + " |")
                    out.append("|" + "---|" * len(p["header"]))
                    out += ["| " + " | ".join(r) + " |" for r in p["rows"]]
                    out.append("")
                elif kind == "figure":
                    out += [f"![{p['title']}]({p['png']})", "",
                            f"*{p['title']}.* {p['caption']} (vector: [{p['svg']}]({p['svg']}); "
                            f"print, {PRINT_DPI} dpi: [{p['print']}]({p['print']}))", ""]
                else:
                    out += [f"- **Absent: {p['title']}.** {p['reason']}", ""]
        absent = self.absents()
        out += ["## Figures without data", ""]
        out += [f"- {a['title']}: {a['reason']}" for a in absent] if absent else ["None: every figure was drawn."]
        return "\n".join(out) + "\n"

    def html(self, heading, preface):
        """The same content as markdown(); inline `code` becomes <code>, Markdown list lines a list."""
        e, attr = inline_html, html.escape
        out = [
            "<!DOCTYPE html>",
            '<html lang="en"><head><meta charset="utf-8">',
            f"<title>{attr(heading)}</title>",
            "<style>body{font-family:sans-serif;max-width:60em;margin:2em auto;padding:0 1em;line-height:1.4}"
            "table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid #bbb;padding:.2em .5em;"
            "text-align:right}th{background:#eee}figure{margin:1.5em 0}img{max-width:100%}"
            "figcaption{font-size:.9em}.absent{color:#a33}code{font-size:.9em;background:#f4f4f4;padding:0 .2em}"
            "</style>",
            "</head><body>",
            f"<h1>{e(heading)}</h1>",
        ]
        items_open = False
        for line in preface:
            if line.startswith("- "):
                if not items_open:
                    out.append("<ul>")
                    items_open = True
                out.append(f"<li>{e(line[2:])}</li>")
                continue
            if items_open:
                out.append("</ul>")
                items_open = False
            if line:
                out.append(f"<p>{e(line)}</p>")
        if items_open:
            out.append("</ul>")
        for title, items in self.sections:
            out.append(f"<h2>{e(title)}</h2>")
            for kind, p in items:
                if kind == "text":
                    out.append(f"<p>{e(p)}</p>")
                elif kind == "table":
                    out.append("<table><tr>" + "".join(f"<th>{e(h)}</th>" for h in p["header"]) + "</tr>")
                    out += ["<tr>" + "".join(f"<td>{e(c)}</td>" for c in r) + "</tr>" for r in p["rows"]]
                    out.append("</table>")
                elif kind == "figure":
                    out.append(
                        f'<figure><img src="{attr(p["svg"])}" alt="{attr(p["title"])}" width="800" height="500">'
                        f'<figcaption><b>{e(p["title"])}.</b> {e(p["caption"])} '
                        f'(<a href="{attr(p["png"])}">PNG</a>, <a href="{attr(p["print"])}">PNG at {PRINT_DPI} dpi</a>)'
                        "</figcaption></figure>"
                    )
                else:
                    out.append(f'<p class="absent"><b>Absent: {e(p["title"])}.</b> {e(p["reason"])}</p>')
        out.append("<h2>Figures without data</h2>")
        absent = self.absents()
        if absent:
            out.append("<ul>" + "".join(f"<li>{e(a['title'])}: {e(a['reason'])}</li>" for a in absent) + "</ul>")
        else:
            out.append("<p>None: every figure was drawn.</p>")
        out.append("</body></html>")
        return "\n".join(out) + "\n"


def inline_html(text):
    """Escaped text with the report's one Markdown inline form, `code`, as <code>."""
    parts = str(text).split("`")
    if len(parts) % 2 == 0:  # an unpaired backtick is a character, not markup
        return html.escape(str(text))
    return "".join(f"<code>{html.escape(p)}</code>" if i % 2 else html.escape(p) for i, p in enumerate(parts))


def small_text(fig):
    """The drawn texts of fig set below MIN_FONT_PT, as 'text (size pt)'."""
    found = {f"{t.get_text()!r} ({t.get_fontsize():g} pt)" for t in fig.findobj(Text)
             if t.get_visible() and t.get_text().strip() and t.get_fontsize() < MIN_FONT_PT}
    return ", ".join(sorted(found))


def plain(v, spec):
    """format(v, spec) without a negative zero: -0.3 at '.0f' is '0', not '-0'."""
    text = format(v, spec)
    return text.lstrip("-") if math.isfinite(v) and float(text) == 0.0 else text


def fmt(v, digits=4):
    return "-" if not math.isfinite(v) else plain(v, f".{digits}g")


# ---------------------------------------------------------------- collision figures (Figs. 5-10, 17)


XLABEL_TIME = "time from first contact (µs)"
# A quantity whose magnitude stays below ROUND_OFF times the scale it is a difference of is numerical
# noise, not physics: it is said so, not plotted as a curve on its own (then misleading) scale.
ROUND_OFF = 1e-6
# Two curves closer than this fraction of their range lie under one another at any print size.
COINCIDE = 0.01


def is_round_off(top, scale):
    return scale > 0 and top <= ROUND_OFF * scale


def round_off_size(top, scale, unit, scale_name):
    """How small a round-off quantity of largest magnitude top is, for a caption."""
    if top == 0:
        return "zero throughout"
    return f"below {top:.1e} {unit}, {top / scale:.0e} of {scale_name} ({scale:.3g} {unit}): round-off"


def panel_note(ax, text, size=9):
    """text in a box across the middle of ax, wrapped to the panel's width and left out of the layout
    (a long line would otherwise squeeze the axes)."""
    width_in = ax.get_subplotspec().get_position(ax.figure).width * WIDTH_IN
    chars = max(20, int(0.8 * width_in * 72 / (0.6 * size)))
    note = ax.text(0.5, 0.5, textwrap.fill(text, chars), transform=ax.transAxes, ha="center", va="center",
                   fontsize=size, bbox={"boxstyle": "round", "facecolor": "white", "edgecolor": "grey", "alpha": 0.9})
    note.set_in_layout(False)


def panels(fig, nrows=1, ncols=1, sharex=False):
    """A grid of axes under a row that holds the figure's one legend, outside the data so that it hides
    none of it; returns (legend axes, [axes row by row]). With sharex only the bottom row has tick labels."""
    grid = fig.add_gridspec(nrows + 1, ncols, height_ratios=[0.01] + [1.0] * nrows)
    legend_ax = fig.add_subplot(grid[0, :])
    legend_ax.axis("off")
    axes = []
    for r in range(nrows):
        for c in range(ncols):
            axes.append(fig.add_subplot(grid[r + 1, c], sharex=axes[c] if sharex and r else None))
    if sharex:
        for ax in axes[:-ncols]:
            ax.tick_params(labelbottom=False)
    return legend_ax, axes


def legend_row(legend_ax, axes, ncols=4):
    """One legend in the row from panels(), of every labelled artist of axes, each label once."""
    entries = {}
    for ax in axes:
        for handle, label in zip(*ax.get_legend_handles_labels()):
            entries.setdefault(label, handle)
    legend_ax.legend(entries.values(), entries.keys(), loc="center", ncols=min(ncols, len(entries)), frameon=False)


def coincidence_note(a, b, unit, reason):
    """The caption's note when curves a and b coincide on the plot: how far apart they are, and why."""
    pairs = [(x, y) for x, y in zip(a, b) if math.isfinite(x) and math.isfinite(y)]
    if not pairs:
        return None
    gap = max(abs(x - y) for x, y in pairs)
    span = max(max(abs(x), abs(y)) for x, y in pairs)
    if span == 0 or gap > COINCIDE * span:
        return None
    apart = "are equal at every sample" if gap == 0 else (
        f"differ by at most {gap:.2g} {unit}, {plain(100 * gap / span, '.2g')} % of the largest value")
    return f"The two grains' curves coincide, grain 2's dashed line on grain 1's wide one: they {apart}{reason}."


class Collision:
    def __init__(self, entry):
        self.name = entry["name"]
        self.label = entry["label"]
        self.rows = read_csv(entry["series"])
        with open(entry["summary"]) as f:
            self.summary = json.load(f)
        c = self.summary["contact"]
        self.start = c["start_s"]
        self.end = c["end_s"]
        self.compression_end = self.start + (c["compression_s"] or 0.0)

    def col(self, key):
        return [number(r[key]) for r in self.rows]

    def t_us(self):
        return [(t - self.start) * 1e6 for t in self.col("t")]

    def peak(self, key):
        return max((abs(v) for v in finite(self.col(key))), default=0.0)

    def approach_speed(self):
        """The scale of the contact velocities: the largest normal relative speed at the contact."""
        return self.peak("v_cz")

    def when(self, t):
        """'12 µs after first contact' for an absolute time t (s), with no negative zero."""
        d = (t - self.start) * 1e6
        if abs(d) < 0.5:
            return "at first contact"
        return f"{plain(abs(d), '.0f')} µs {'before' if d < 0 else 'after'} first contact"

    def round_off_note(self, key, scale, what, unit, scale_name, meaning, shown):
        """A note when column key is round-off next to scale (a quantity that vanishes by symmetry keeps
        the rounding error of the ~1e5 steps of a contact), else None."""
        top = self.peak(key)
        if not is_round_off(top, scale):
            return None
        return f"{what[0].upper()}{what[1:]} is {round_off_size(top, scale, unit, scale_name)}, so {shown}; {meaning}."

    def shade(self, ax):
        """Compression and restitution as background bands (METHOD.md §3)."""
        ax.axvspan(0.0, (self.compression_end - self.start) * 1e6, color="tab:red", alpha=0.08, label="compression")
        ax.axvspan((self.compression_end - self.start) * 1e6, (self.end - self.start) * 1e6, color="tab:green",
                   alpha=0.08, label="restitution")


# The paper's example collision (60 deg, 0.9 m/s; Section 4.1, METHOD.md sections 3 and 7).
PAPER_EXAMPLE = {"compression_us": 49.0, "contact_us": 142.0, "peak_normal_force_N": 1.0, "energetic_cor": 0.474,
                 "stages": ["compression + positive deceleration slip", "compression + reverse acceleration slip",
                            "restitution + reverse acceleration slip", "restitution + reverse deceleration slip"]}


def paper_section_4_1(rep, s):
    """The example collision beside the paper's Section 4.1, point by point, each difference with its reason."""
    contact, cor, stages = s["contact"], s["cor"], s.get("stages") or []
    num = lambda v: v if v is not None else math.nan
    comp_us, dur_us = num(contact["compression_s"]) * 1e6, num(contact["duration_s"]) * 1e6
    peak, impulse = num(contact["peak_normal_force_N"]), num(contact.get("normal_impulse_Ns"))
    mean_force = impulse / (dur_us * 1e-6) if dur_us > 0 else math.nan
    slip = [f"{st['phase']} + {st['slip'].replace('_', ' ')}" for st in stages]
    d_rot = sum(st[b]["delta_rotational_J"] for st in stages for b in ("body1", "body2"))
    d_trans = sum(st[b]["delta_translational_J"] for st in stages for b in ("body1", "body2"))
    w_t = sum(st["work_tangential_J"] for st in stages)
    w_n = sum(abs(st["work_normal_J"]) for st in stages)
    paper_stage_set = {"positive_deceleration", "reverse_acceleration", "reverse_deceleration"}
    seen = {st["slip"] for st in stages}
    rows = [
        ["compression (µs)", fmt(PAPER_EXAMPLE["compression_us"], 3), fmt(comp_us, 3),
         f"{100 * (comp_us / PAPER_EXAMPLE['compression_us'] - 1):+.0f} %: Hertz stiffness of the tip spheres (r = 1.9-2.0 mm) "
         "and the effective mass at the contact set it; the paper's sphere layout is not published"],
        ["whole contact (µs)", fmt(PAPER_EXAMPLE["contact_us"], 3), fmt(dur_us, 3),
         f"{100 * (dur_us / PAPER_EXAMPLE['contact_us'] - 1):+.0f} %: restitution lasts {fmt(dur_us - comp_us, 3)} µs "
         f"against the paper's {fmt(PAPER_EXAMPLE['contact_us'] - PAPER_EXAMPLE['compression_us'], 3)} µs; the shape of "
         "the tip (its spheres and their overlap) decides the pulse and the paper's layout is not published"],
        ["peak normal force (N)", "of order 1", fmt(peak, 3),
         f"the normal impulse ({fmt(impulse * 1e3, 3)} mN s) is what the measured rebound demands; spread over the contact "
         f"it is {fmt(mean_force, 3)} N on average, and a Hertz pulse peaks at about twice its mean"],
        ["slip stages", "; ".join(PAPER_EXAMPLE["stages"]), "; ".join(slip) or "-",
         ("the paper's three slip states all occur" if paper_stage_set <= seen else
          f"missing: {', '.join(sorted(paper_stage_set - seen)) or '-'}") +
         f"; friction works {fmt(abs(w_t), 2)} J against {fmt(w_n, 2)} J of normal work: the grains meet nearly mirrored "
         "(the scatter of one repeat), so the sliding speed is small and stages change on small fluctuations"],
        ["energy exchange", "rotational energy rises from zero while translational energy falls",
         f"translational {fmt(d_trans * 1e6, 3)} µJ, rotational {fmt(d_rot * 1e6, 3)} µJ (both grains)",
         "the same exchange: the eccentric tip contact turns translation into spin" if d_rot > 0 > d_trans else
         "differs from the paper's"],
        ["energetic COR (Eq. 30)", fmt(PAPER_EXAMPLE["energetic_cor"], 3), fmt(num(cor["energetic"]), 3),
         "the paper's value is its fixed point F(e) = e; cordem's is the energetic COR of the collision that matches the "
         "measured velocities, whose input COR is higher (EDEM's damping of two tip pairs with the clump masses)"],
    ]
    rep.text("Comparison with the paper's Section 4.1 (60°, 0.9 m/s), point by point:")
    rep.table(["quantity", "paper", "cordem", "difference and why"], rows)


def collision_figures(rep, collisions, example_name):
    rep.section("Example collision")
    example = next((c for c in collisions if c.name == example_name), None)
    titles = [
        ("fig05_forces", "Fig. 5: contact forces on grain 1"),
        ("fig06_normal_velocity", "Fig. 6: normal relative velocity at the contact point"),
        ("fig07_sliding", "Fig. 7: slip angle and sliding velocity"),
        ("fig08_translational_energy", "Fig. 8: translational kinetic energy"),
        ("fig09_rotational_energy", "Fig. 9: rotational kinetic energy"),
        ("fig10_velocities", "Fig. 10: velocities before and after the collision"),
    ]
    if example is None:
        for _, title in titles:
            rep.absent(title, "no collision export (bodies.csv, contacts.csv) was found; simulate one into "
                              "DIR/collisions/<angle>deg_<velocity>ms or pass --collisions")
        return
    s = example.summary
    rep.text(f"Example: {example.label} (export folder `{example.name}`). Bodies {s['bodies'][0]} (grain 1) and "
             f"{s['bodies'][1]} (grain 2).")
    cor, contact = s["cor"], s["contact"]
    num = lambda v: fmt(v if v is not None else math.nan)
    rep.table(
        ["energetic COR (paper, Eq. 30-31)", "energetic, direct work", "kinematic", "kinetic", "contact (µs)",
         "compression (µs)", "peak normal force (N)"],
        [[num(cor["energetic"]), num(cor["energetic_direct_work"]), num(cor["kinematic"]), num(cor["kinetic"]),
          num((contact["duration_s"] or math.nan) * 1e6), num((contact["compression_s"] or math.nan) * 1e6),
          num(contact["peak_normal_force_N"])]],
    )
    paper_section_4_1(rep, s)
    t = example.t_us()
    xlabel = XLABEL_TIME
    approach = example.approach_speed()
    ft_noise = example.round_off_note("ft", example.peak("fn"), "the tangential force", "N", "the peak normal force",
                                      "the contact transmits no friction", "it is not drawn")

    def forces(fig):
        # Friction is a few per cent of the normal force: each gets a panel at its own scale.
        legend_ax, (top, bottom) = panels(fig, 2, 1, sharex=True)
        for ax in (top, bottom):
            example.shade(ax)
        top.plot(t, example.col("fn"), color="black", label="normal force Fₙ")
        top.set_ylabel("normal force (N)")
        bottom.set_xlabel(xlabel)
        bottom.set_ylabel("tangential force (N)")
        if ft_noise:
            panel_note(bottom, ft_noise)
            bottom.set_ylim(-0.05 * example.peak("fn"), example.peak("fn"))
        else:
            bottom.plot(t, example.col("ft"), color="tab:purple", lw=2.0, label="tangential force |Fₜ|")
            for k, c, ls in (("ftx", "tab:cyan", "--"), ("fty", "tab:olive", ":"), ("ftz", "tab:brown", "-.")):
                bottom.plot(t, example.col(k), color=c, lw=1.2, ls=ls, label=f"Fₜ, {k[-1]} component")
            bottom.axhline(0.0, color="grey", lw=0.8)
        legend_row(legend_ax, (top, bottom), ncols=4)
        return ft_noise

    rep.figure(titles[0][0], titles[0][1], "Forces on grain 1 from grain 2 against the time from first contact: "
               "normal force (top) and tangential (friction) force (bottom" +
               ("" if ft_noise else ", as magnitude and as its components in the space frame") +
               "). Shaded: compression (red) and restitution (green).", forces)

    def normal_velocity(fig):
        ax = fig.add_subplot(1, 1, 1)
        example.shade(ax)
        ax.plot(t, example.col("v_cz"), color="black", marker=".", ms=3, label="exported samples")
        ax.axhline(0.0, color="grey", lw=0.8)
        ax.set_xlabel(xlabel)
        ax.set_ylabel("normal relative velocity at the contact (m/s)")
        ax.legend(loc="lower right")

    rep.figure(titles[1][0], titles[1][1], "Normal component v_cz of the relative velocity at the contact point "
               "against the time from first contact, one dot per exported sample: negative while the grains approach "
               "(compression, red), positive while they separate (restitution, green).", normal_velocity)

    vs_noise = example.round_off_note("vs", approach, "the sliding speed", "m/s", "the normal approach speed",
                                      "the contact does not slide and the slip angle is undefined",
                                      "it is drawn on the scale of the approach speed")

    def sliding(fig):
        legend_ax, (ax,) = panels(fig)
        example.shade(ax)
        ax.set_xlabel(xlabel)
        if vs_noise:
            # Drawn on the scale of the approach speed, where round-off is the flat line it is.
            ax.plot(t, example.col("vs"), color="tab:red", label="sliding speed")
            ax.set_ylim(-0.05 * approach, approach)
            ax.set_ylabel("sliding speed at the contact (m/s)")
            panel_note(ax, vs_noise)
            legend_row(legend_ax, [ax])
            return vs_noise
        ax.plot(t, example.col("slip_angle_deg"), color="tab:blue", label="slip angle")
        ax.set_ylim(0, 180)
        ax.set_yticks(range(0, 181, 30))
        ax.set_ylabel("slip angle to the initial sliding direction (°)", color="tab:blue")
        ax2 = ax.twinx()
        ax2.plot(t, example.col("vs"), color="tab:red", ls="--", label="sliding speed")
        ax2.set_ylabel("sliding speed at the contact (m/s)", color="tab:red")
        ax2.set_ylim(bottom=0)
        ax2.grid(False)
        ax2.spines["right"].set_visible(True)
        legend_row(legend_ax, [ax, ax2])
        return None

    rep.figure(titles[2][0], titles[2][1], "Sliding speed at the contact against the time from first contact." if vs_noise
               else "Slip angle (left axis), the direction of the sliding velocity at the contact measured from its "
               "initial direction (below 90° the contact slides forward, above 90° in reverse; undefined while it "
               "sticks), and sliding speed |v_s| (right axis, dashed) against the time from first contact.", sliding)

    trans_scale = max(finite([(a + b) * 1e6 for a, b in zip(example.col("ke_trans1"), example.col("ke_trans2"))]),
                      default=0.0)

    def energy(key, ylabel):
        def draw(fig):
            ax = fig.add_subplot(1, 1, 1)
            example.shade(ax)
            per_grain = [[x * 1e6 for x in example.col(f"{key}{g}")] for g in (1, 2)]
            total = [a + b for a, b in zip(*per_grain)]
            # Grain 2 is drawn thin and dashed over grain 1's wide line, so both show where they coincide.
            ax.plot(t, per_grain[0], color=GRAIN_COLOURS[0], lw=3.0, zorder=2, label="grain 1")
            ax.plot(t, per_grain[1], color=GRAIN_COLOURS[1], lw=1.5, ls="--", zorder=3, label="grain 2")
            ax.plot(t, total, color="black", lw=1.0, ls="-.", zorder=4, label="both grains")
            ax.set_xlabel(xlabel)
            ax.set_ylabel(ylabel)
            ax.legend(loc="best")
            top = max(finite([abs(v) for v in total]), default=0.0)
            if key == "ke_rot" and is_round_off(top, trans_scale):
                # Spin that is round-off next to the translational energy: drawn on that scale, and said so.
                size = round_off_size(top, trans_scale, "µJ", "the translational energy")
                note = (f"The rotational energy of both grains is {size}, so it is drawn on the scale of the "
                        "translational energy; the grains do not spin.")
                ax.set_ylim(-0.05 * trans_scale, trans_scale)
                panel_note(ax, note)
                return note
            return coincidence_note(*per_grain, "µJ", reasons[key])
        return draw

    # Why the grains' energies can coincide: grain 2 moving as grain 1's mirror image, each velocity
    # (or angular velocity) component equal in magnitude, which the data show or do not.
    def mirrored(prefix, what):
        c1 = [[abs(number(r[f"{prefix}1{a}"])) for a in "xyz"] for r in example.rows]
        c2 = [[abs(number(r[f"{prefix}2{a}"])) for a in "xyz"] for r in example.rows]
        gap = max((math.dist(a, b) for a, b in zip(c1, c2)), default=math.nan)
        top = max((math.hypot(*a) for a in c1), default=math.nan)
        if not (math.isfinite(gap) and top > 0 and gap <= COINCIDE * top):
            return ""
        if gap == 0:
            return (f"; each {what} component of grain 2 equals grain 1's in magnitude: the two grains move as "
                    "mirror images of each other (a mirror-symmetric collision)")
        return (f"; each {what} component of grain 2 matches grain 1's in magnitude to within "
                f"{plain(100 * gap / top, '.2g')} % of the largest: the two grains move as mirror images of each "
                "other (a nearly mirror-symmetric collision)")

    reasons = {"ke_trans": mirrored("v", "velocity"), "ke_rot": mirrored("w", "angular velocity")}

    rep.figure(titles[3][0], titles[3][1], "Translational kinetic energy ½MV² of grain 1 (wide line), grain 2 "
               "(dashed) and both together against the time from first contact.",
               energy("ke_trans", "translational kinetic energy (µJ)"))
    rep.figure(titles[4][0], titles[4][1], "Rotational kinetic energy ½ω·Iω of grain 1 (wide line), grain 2 "
               "(dashed) and both together against the time from first contact.",
               energy("ke_rot", "rotational kinetic energy (µJ)"))

    def velocities(fig):
        before, after = example.rows[0], example.rows[-1]
        legend_ax, (ax, ax_w) = panels(fig, 1, 2)
        names = ["VX", "VY", "VZ"]
        width = 0.2
        for g in (1, 2):
            for j, (row, when, hatch) in enumerate(((before, "before", ""), (after, "after", "//"))):
                x = [i + (2 * (g - 1) + j - 1.5) * width for i in range(3)]
                vals = [number(row[f"v{g}{a}"]) for a in "xyz"]
                ax.bar(x, vals, width, color=GRAIN_COLOURS[g - 1], hatch=hatch, edgecolor="black", lw=0.5,
                       label=f"grain {g} {when}")
        ax.set_xticks(range(3), names)
        ax.axhline(0.0, color="grey", lw=0.8)
        ax.set_ylabel("velocity (m/s)")
        legend_row(legend_ax, [ax])
        ax = ax_w
        for g in (1, 2):
            for j, (row, when, hatch) in enumerate(((before, "before", ""), (after, "after", "//"))):
                ax.bar((2 * (g - 1) + j - 1.5) * width, number(row[f"w{g}y"]), width, color=GRAIN_COLOURS[g - 1],
                       hatch=hatch, edgecolor="black", lw=0.5)
        ax.set_xticks([0.0], ["ωY"])
        ax.axhline(0.0, color="grey", lw=0.8)
        ax.set_ylabel("angular velocity (rad/s)")

    first, last = (number(example.rows[i]["t"]) for i in (0, -1))
    rep.figure(titles[5][0], titles[5][1], f"Centre-of-mass velocity components VX, VY, VZ (left) and angular "
               f"velocity ωY about the Y axis (right) of grain 1 (blue) and grain 2 (orange), {example.when(first)} "
               f"(plain bars, before) and {example.when(last)} (hatched, after).", velocities)


def force_curves(rep, collisions):
    rep.section("Contact forces per condition")
    title = "Fig. 17: normal and tangential force per impact condition"
    if not collisions:
        rep.absent(title, "no collision exports were found")
        return

    # A tangential force that is round-off next to its collision's normal force is left out, and said so.
    noise = [c for c in collisions if is_round_off(c.peak("ft"), c.peak("fn"))]
    note = None
    if noise:
        top = max(c.peak("ft") / c.peak("fn") for c in noise)
        which = "every collision" if len(noise) == len(collisions) else ", ".join(c.label for c in noise)
        size = "zero throughout" if top == 0 else f"below {top:.0e} of the peak normal force, round-off"
        note = f"Tangential force of {which}: {size}, so it is not drawn; the contact transmits no friction."

    def draw(fig):
        styles = ("-", "--", "-.", ":")
        legend_ax, axes = panels(fig, 1, 2)
        for ax, (key, label) in zip(axes, (("fn", "normal force Fₙ (N)"), ("ft", "tangential force |Fₜ| (N)"))):
            for j, c in enumerate(collisions):
                if key == "fn" or c not in noise:
                    ax.plot(c.t_us(), c.col(key), ls=styles[j // 10 % len(styles)], label=c.label)
            if key == "ft" and len(noise) == len(collisions):
                ax.set_xlim(axes[0].get_xlim())
                ax.set_ylim(0, max(c.peak("fn") for c in collisions))
                panel_note(ax, note)
            ax.set_xlabel(XLABEL_TIME)
            ax.set_ylabel(label)
        legend_row(legend_ax, axes[:1], ncols=5)
        return note

    rep.figure("fig17_force_curves", title, "Normal force (left) and magnitude of the tangential force (right) on "
               "grain 1 against the time from first contact, one line per exported collision (impact angle, impact "
               "velocity).", draw)


# ---------------------------------------------------------------- calibration figures (Figs. 11, 15, 16)


def calibration_figures(rep, campaign):
    cal_path, trace_path, ivc_path = campaign.get("calibration"), campaign.get("trace"), campaign.get("input_vs_calculated")
    calibration = read_csv(cal_path) if cal_path else []
    trace = read_csv(trace_path) if trace_path else []

    rep.section("Calibration")
    if calibration:
        rep.table(
            ["angle (°)", "velocity (m/s)", "e_K", "status", "calibrated COR", "CI", "fit k2, k1, k0", "R²"],
            [[r["impact_angle_deg"], r["impact_velocity_m_s"], r["kinematic_cor_mean"], r.get("status", ""),
              fmt(number(r["calibrated_cor"])),
              f"[{fmt(number(r.get('ci_low')))}, {fmt(number(r.get('ci_high')))}]",
              ", ".join(fmt(number(r.get(k))) for k in ("fit_k2", "fit_k1", "fit_k0")),
              fmt(number(r.get("fit_r_squared")))] for r in calibration],
        )
    title11 = "Fig. 11: calculated against input COR with the quadratic fit"
    if not calibration or not trace:
        rep.absent(title11, "needs calibration.csv and trace.csv of a campaign")
    else:
        for r in calibration:
            angle, speed = number(r["impact_angle_deg"]), number(r["impact_velocity_m_s"])
            cor = r.get("cor") or "energetic"
            points = [t for t in trace if number(t["impact_angle_deg"]) == angle
                      and number(t["impact_velocity_m_s"]) == speed]
            sweep = [(number(t["input_cor"]), number(t.get(cor, "nan"))) for t in points if t["stage"].startswith("sweep")]
            golden = [(number(t["input_cor"]), number(t.get(cor, "nan"))) for t in points if t["stage"].startswith("golden")]
            if not sweep and not golden:
                rep.absent(f"{title11} ({condition_label(angle, speed)})", "trace.csv has no sweep or golden-section "
                           "simulations for this condition")
                continue
            k = [number(r.get(f"fit_k{i}")) for i in range(3)]
            e_cal = number(r["calibrated_cor"])

            def draw(fig, sweep=sweep, golden=golden, k=k, e_cal=e_cal, cor=cor):
                ax = fig.add_subplot(1, 1, 1)
                xs = [p[0] for p in sweep + golden]
                lo, hi = min(xs), max(xs)
                pad = 0.05 * (hi - lo if hi > lo else 1.0)
                grid = [lo - pad + (hi - lo + 2 * pad) * i / 100 for i in range(101)]
                ax.plot(grid, grid, color="grey", ls=":", label="calculated = input")
                if golden:
                    ax.plot(*zip(*golden), "s", mfc="none", color="tab:grey", label="golden-section runs")
                if sweep:
                    ax.plot(*zip(*sweep), "o", color="tab:blue", label="single-factor sweep runs")
                if all(math.isfinite(v) for v in k):
                    ax.plot(grid, [k[2] * e * e + k[1] * e + k[0] for e in grid], color="tab:blue",
                            label=f"quadratic fit {k[2]:.3g} e² {k[1]:+.3g} e {k[0]:+.3g}".replace("-", "−"))
                if math.isfinite(e_cal):
                    ax.plot([e_cal], [e_cal], "*", ms=14, color="tab:red", label=f"calibrated {e_cal:.3f}")
                ax.set_xlabel("input COR")
                ax.set_ylabel(f"calculated COR ({cor.replace('_', ' ')})")
                ax.legend(loc="best")

            rep.figure(f"fig11_fit_{condition_slug(angle, speed)}", f"{title11} ({condition_label(angle, speed)})",
                       f"The COR calculated from each simulation of the calibration at this condition (the {cor.replace('_', ' ')} COR) "
                       "against its input COR: single-factor sweep runs (dots) and golden-section runs (open squares), the "
                       "quadratic fit through them and the diagonal calculated = input; the calibrated COR (star) is where "
                       "the fit meets the diagonal.", draw)

    title15 = "Fig. 15: input against calculated COR for kinematic and calibrated input"
    rows = read_csv(ivc_path) if ivc_path else []
    if not rows:
        rep.absent(title15, "needs input_vs_calculated.csv of a campaign")
    else:
        rep.table(["angle (°)", "velocity (m/s)", "input", "e_input", "e_calculated (mean ± sd)", "difference"],
                  [[r["impact_angle_deg"], r["impact_velocity_m_s"], r["input"], fmt(number(r["input_cor"])),
                    f"{fmt(number(r['calculated_mean']))} ± {fmt(number(r['calculated_sd']))}",
                    fmt(number(r["difference"]), 3)] for r in rows])

        def draw(fig):
            legend_ax, (ax, ax2) = panels(fig, 1, 2)
            allx = []
            for kind, colour, marker in (("kinematic", "tab:orange", "o"), ("calibrated", "tab:blue", "s")):
                sel = [r for r in rows if r["input"] == kind]
                if not sel:
                    continue
                x = [number(r["input_cor"]) for r in sel]
                y = [number(r["calculated_mean"]) for r in sel]
                sd = [number(r["calculated_sd"]) for r in sel]
                allx += x + y
                ax.errorbar(x, y, yerr=[s if math.isfinite(s) else 0.0 for s in sd], fmt=marker, color=colour,
                            capsize=3, label=f"{kind} COR as input")
                labels = [condition_label(number(r["impact_angle_deg"]), number(r["impact_velocity_m_s"])) for r in sel]
                ax2.plot(range(len(sel)), [number(r["difference"]) for r in sel], marker, color=colour)
                ax2.set_xticks(range(len(sel)), labels, rotation=45, ha="right", rotation_mode="anchor")
            f = finite(allx)
            if f:
                ax.plot([min(f), max(f)], [min(f), max(f)], color="grey", ls=":", label="calculated = input")
            ax.set_xlabel("input COR")
            ax.set_ylabel("calculated COR (mean ± sd)")
            ax2.axhline(0.0, color="grey", lw=0.8)
            ax2.set_ylabel("calculated − input COR")
            legend_row(legend_ax, [ax])

        inputs = " and ".join(f"the {name} ({mark})" for kind, name, mark in (
            ("kinematic", "measured kinematic COR", "circles"), ("calibrated", "calibrated COR", "squares"))
            if any(r["input"] == kind for r in rows))
        rep.figure("fig15_input_vs_calculated", title15, "Left: the COR calculated from the simulations (mean ± sd "
                   f"over the repeats) against the input COR, with {inputs} as input; a COR that reproduces itself "
                   "lies on the diagonal. Right: the difference calculated − input per impact condition, zero for a "
                   "COR that reproduces itself.", draw)

    title16 = "Fig. 16: energetic COR against impact angle and impact velocity"
    usable = [r for r in calibration if math.isfinite(number(r["calibrated_cor"]))]
    if not usable:
        rep.absent(title16, "needs calibration.csv with calibrated values")
    else:

        def draw(fig):
            speeds = {}
            angles = {}
            for r in usable:
                speeds.setdefault(number(r["impact_velocity_m_s"]), []).append(r)
                angles.setdefault(number(r["impact_angle_deg"]), []).append(r)
            # The paper varies the angle at 0.9 m/s and the velocity at 60 deg: take the richest series of each.
            at_speed = max(speeds.items(), key=lambda kv: len(kv[1]))
            at_angle = max(angles.items(), key=lambda kv: len(kv[1]))
            legend_ax, axes = panels(fig, 1, 2)
            for ax, (series, key, xlabel, fixed) in zip(axes, (
                    (at_speed[1], "impact_angle_deg", "impact angle (°)", f"at {at_speed[0]:g} m/s"),
                    (at_angle[1], "impact_velocity_m_s", "impact velocity (m/s)", f"at {at_angle[0]:g}°"))):
                series = sorted(series, key=lambda r: number(r[key]))
                x = [number(r[key]) for r in series]
                # The measured method reports the energetic COR of the calibrated collision beside the input COR.
                energetic = [number(r.get("energetic_cor")) for r in series]
                if all(math.isfinite(v) for v in energetic):
                    sd = [number(r.get("energetic_cor_sd")) for r in series]
                    ax.errorbar(x, energetic, yerr=[v if math.isfinite(v) else 0.0 for v in sd], fmt="o-",
                                color="tab:blue", capsize=3, label="energetic COR of the calibrated collision")
                    e = [number(r["calibrated_cor"]) for r in series]
                    ax.plot(x, e, "^:", color="tab:green", label="calibrated input COR")
                else:
                    e = [number(r["calibrated_cor"]) for r in series]
                    lo = [number(r.get("ci_low")) for r in series]
                    hi = [number(r.get("ci_high")) for r in series]
                    err = [[v - l if math.isfinite(l) else 0.0 for v, l in zip(e, lo)],
                           [h - v if math.isfinite(h) else 0.0 for v, h in zip(e, hi)]]
                    ax.errorbar(x, e, yerr=err, fmt="o-", color="tab:blue", capsize=3, label="calibrated energetic COR")
                ek = [number(r["kinematic_cor_mean"]) for r in series]
                eks = [number(r.get("kinematic_cor_stdev")) for r in series]
                ax.errorbar(x, ek, yerr=[s if math.isfinite(s) else 0.0 for s in eks], fmt="s--", mfc="none",
                            color="tab:orange", capsize=3, label="measured kinematic COR")
                ax.set_xlabel(xlabel)
                ax.set_ylabel("coefficient of restitution")
                ax.set_title(fixed)
            legend_row(legend_ax, axes, ncols=3)

        measured = all(math.isfinite(number(r.get("energetic_cor"))) for r in usable)
        shown = ("the energetic COR of the calibrated collision (mean ± sd) and the calibrated input COR" if measured
                 else "the calibrated energetic COR with its confidence interval")
        rep.figure("fig16_cor_vs_condition", title16, f"Against the impact angle (left) and the impact velocity "
                   f"(right), each at the fixed value with most conditions: {shown}, and the measured kinematic COR "
                   "(mean ± sd) for reference.", draw)


# ---------------------------------------------------------------- simulation against experiment (Figs. 13-14)


def trends_text(rep, rows, campaign):
    """The paper's trends (energetic COR rising with angle, falling with speed) against what the data say."""
    cal = read_csv(campaign["calibration"]) if campaign.get("calibration") else []
    energetic = {(number(r["impact_angle_deg"]), number(r["impact_velocity_m_s"])): number(r.get("energetic_cor"))
                 for r in cal}
    rebound = {}
    for r in rows:
        if r["quantity"] == "vx":
            c = (number(r["impact_angle_deg"]), number(r["impact_velocity_m_s"]))
            rebound.setdefault(c, []).append(number(r["measured_mean"]) / (c[1] * math.cos(math.radians(c[0]))))
    if not rebound or not energetic:
        return
    by_speed = max({c[1] for c in rebound}, key=lambda v: sum(1 for c in rebound if c[1] == v))
    by_angle = max({c[0] for c in rebound}, key=lambda a: sum(1 for c in rebound if c[0] == a))
    series = [("angle", sorted(c for c in rebound if c[1] == by_speed), f"at {by_speed:g} m/s", lambda c: f"{c[0]:g}°"),
              ("speed", sorted(c for c in rebound if c[0] == by_angle), f"at {by_angle:g}°", lambda c: f"{c[1]:g} m/s")]
    for name, cs, where, label in series:
        e = ", ".join(f"{label(c)}: {fmt(energetic.get(c, math.nan), 3)}" for c in cs)
        q = ", ".join(f"{label(c)}: {fmt(sum(rebound[c]) / len(rebound[c]), 3)}" for c in cs)
        rep.text(f"Over {name} ({where}): energetic COR of the calibrated collisions {e}. The measured rebound "
                 f"|VX| / (V cos θ), mean of both grains: {q}. The paper finds the energetic COR rising with the "
                 "angle and falling with the speed; these measurements, whose spin follows VX, carry neither trend, "
                 "and a calibration that reproduces them cannot show one.")


def measured_figures(rep, campaign):
    """Figs. 13-14 of the measured calibration: every condition's simulated against measured magnitudes."""
    path = campaign.get("measured_comparison")
    if not path:
        return
    rows = read_csv(path)
    judged = [r for r in rows if r["inside_2sd"] in ("0", "1")]
    rel = [number(r["relative_error"]) for r in rows if r["quantity"] != "vy"]
    rep.section("Measured calibration against the experiment")
    rep.text(f"Inside the experiment's mean ± 2 sd: {sum(r['inside_2sd'] == '1' for r in judged)} of {len(judged)} "
             f"values; mean relative error on VX, VZ and wY: {fmt(100 * sum(rel) / len(rel) if rel else math.nan, 3)} %.")
    names = {q: (label, unit) for q, label, unit in QUANTITIES}
    trends_text(rep, rows, campaign)
    for grain in ("1", "2"):
        sel = [r for r in rows if r["grain"] == grain]

        def draw(fig, sel=sel):
            legend_ax, axes = panels(fig, 2, 2, sharex=True)
            for ax, (q, label, unit) in zip(axes, QUANTITIES):
                qs = [r for r in sel if r["quantity"] == q]
                x = list(range(len(qs)))
                for side, colour, offset, lab in (("simulated", "tab:blue", -0.15, "simulation"),
                                                  ("measured", "tab:orange", 0.15, "experiment")):
                    y = [number(r[f"{side}_mean"]) for r in qs]
                    e = [number(r[f"{side}_sd"]) for r in qs]
                    ax.errorbar([v + offset for v in x], y, yerr=[v if math.isfinite(v) else 0.0 for v in e],
                                fmt="o" if side == "simulated" else "s", color=colour, capsize=2, label=lab)
                # Shared x axis: the conditions are named once, under the lower panels.
                ax.set_xticks(x, [short_condition(number(r["impact_angle_deg"]), number(r["impact_velocity_m_s"]))
                                  for r in qs], rotation=90)
                ax.set_ylabel(f"|{label}| ({unit})")
            legend_row(legend_ax, axes)
            fig.supxlabel("impact condition: angle (°) / velocity (m/s)", fontsize=9)

        rep.figure(f"fig{12 + int(grain)}_measured_grain{grain}",
                   f"Fig. {12 + int(grain)}: grain {grain}, simulated (calibrated inputs) against measured",
                   f"Magnitudes of grain {grain}'s velocity components VX, VY, VZ and angular velocity ωY after the "
                   "collision, per impact condition: simulation with the calibrated inputs (circles) and experiment "
                   "(squares), mean ± sd over 5 repeats on each side (the paper prints magnitudes).", draw)
    rep.table(["condition", "grain", "quantity", "simulated", "measured mean ± sd", "inside 2 sd", "rel. error"],
              [[condition_label(number(r["impact_angle_deg"]), number(r["impact_velocity_m_s"])), r["grain"],
                f"{names[r['quantity']][0]} ({names[r['quantity']][1]})", fmt(number(r["simulated_mean"])),
                f"{fmt(number(r['measured_mean']))} ± {fmt(number(r['measured_sd']))}",
                {"1": "yes", "0": "no"}.get(r["inside_2sd"], "-"), fmt(number(r["relative_error"]), 3)] for r in rows])


def verification_figures(rep, manifest):
    rep.section("Simulation against experiment")
    title = "Figs. 13-14: simulated against measured post-collision velocities"
    path = manifest.get("verification_table")
    if not path:
        if not manifest.get("campaign", {}).get("measured_comparison"):  # else the measured calibration drew them
            rep.absent(title, manifest.get("verification_note") or "no experiment data was given")
        return
    rows = read_csv(path)
    names = {q: (label, unit) for q, label, unit in QUANTITIES}
    rep.table(["condition", "quantity", "grain", "simulated mean ± sd", "measured mean ± sd", "difference",
               "rel. error", "inside 2 sd", "Welch p"],
              [[condition_label(number(r["impact_angle_deg"]), number(r["impact_velocity_m_s"])),
                f"{names[r['quantity']][0]} ({names[r['quantity']][1]})", r["grain"],
                f"{fmt(number(r['sim_mean']))} ± {fmt(number(r['sim_sd']))}",
                f"{fmt(number(r['exp_mean']))} ± {fmt(number(r['exp_sd']))}", fmt(number(r["difference"])),
                fmt(number(r["relative_error"]), 3), {"1": "yes", "0": "no"}.get(r["inside_2sd"], "-"),
                fmt(number(r["welch_p"]), 3)] for r in rows])
    judged = [r for r in rows if r["inside_2sd"] in ("0", "1")]
    rel = finite([number(r["relative_error"]) for r in rows])
    rep.text(f"Inside measured mean ± 2 sd: {sum(r['inside_2sd'] == '1' for r in judged)} of {len(judged)}; "
             f"mean relative error {fmt(sum(rel) / len(rel) if rel else math.nan, 3)}. VZ is referred to the "
             "separation instant on both sides (docs/laboratory.md).")
    conditions = []
    for r in rows:
        c = (number(r["impact_angle_deg"]), number(r["impact_velocity_m_s"]))
        if c not in conditions:
            conditions.append(c)
    for angle, speed in conditions:
        sel = [r for r in rows if number(r["impact_angle_deg"]) == angle and number(r["impact_velocity_m_s"]) == speed]

        def draw(fig, sel=sel):
            legend_ax, axes = panels(fig, 2, 2)
            for ax, (q, label, unit) in zip(axes, QUANTITIES):
                qs = [r for r in sel if r["quantity"] == q]
                grains = [r["grain"] for r in qs]
                for j, (side, colour) in enumerate((("sim", "tab:blue"), ("exp", "tab:orange"))):
                    x = [g - 0.2 + 0.4 * j for g in range(len(qs))]
                    y = [number(r[f"{side}_mean"]) for r in qs]
                    e = [number(r[f"{side}_sd"]) for r in qs]
                    ax.bar(x, y, 0.4, yerr=[v if math.isfinite(v) else 0.0 for v in e], capsize=3, color=colour,
                           label="simulation" if side == "sim" else "experiment")
                ax.set_xticks(range(len(qs)), [f"grain {g}" for g in grains])
                ax.axhline(0.0, color="grey", lw=0.8)
                ax.set_ylabel(f"{label} ({unit})")
            legend_row(legend_ax, axes)

        rep.figure(f"fig13_verification_{condition_slug(angle, speed)}", f"{title} ({condition_label(angle, speed)})",
                   "Velocity components VX, VY, VZ and angular velocity ωY of each grain after the collision: "
                   "simulation (blue) and experiment (orange), mean ± sd over the repeats of each side.", draw)


def main():
    if len(sys.argv) != 2:
        sys.stderr.write("usage: make_report.py MANIFEST.json (written by `cordem report`)\n")
        return 2
    with open(sys.argv[1]) as f:
        manifest = json.load(f)
    rep = Report(manifest["out"])
    collisions = [Collision(c) for c in manifest.get("collisions", [])]
    collision_figures(rep, collisions, manifest.get("example"))
    calibration_figures(rep, manifest.get("campaign", {}))
    measured_figures(rep, manifest.get("campaign", {}))
    verification_figures(rep, manifest)
    force_curves(rep, collisions)

    heading = "cordem report"
    preface = [f"Campaign folder: `{manifest.get('source', '')}`.", "", "Inputs:"]
    preface += [f"- {name}: `{path}`" if path else f"- {name}: absent" for name, path in manifest.get("inputs", [])]
    out = Path(manifest["out"])
    (out / "report.md").write_text(rep.markdown(heading, preface), encoding="utf-8")
    (out / "report.html").write_text(rep.html(heading, preface), encoding="utf-8")
    print(f"{out / 'report.md'}: {len(rep.figures())} figures, {len(rep.absents())} absent")
    for fig in rep.figures():
        print(f"  {fig['png']}  {fig['svg']}")
    for a in rep.absents():
        print(f"  absent: {a['title']}: {a['reason']}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
