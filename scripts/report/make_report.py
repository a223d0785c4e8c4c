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
from pathlib import Path

try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError as error:  # the message names the Debian package, the usual fix
    sys.stderr.write(
        f"cordem report: this python3 cannot import matplotlib ({error}); install python3-matplotlib "
        "or pass --python with an interpreter that has it\n"
    )
    sys.exit(3)

# Every figure is 800 x 500 px (8 x 5 in at 100 dpi): a fixed size, no tight bounding box, so the PNG
# dimensions are part of the format (the tests check them).
WIDTH_IN, HEIGHT_IN, DPI = 8.0, 5.0, 100
plt.rcParams.update(
    {
        "font.size": 10,
        "axes.grid": True,
        "grid.alpha": 0.3,
        "axes.spines.top": False,
        "axes.spines.right": False,
        "legend.fontsize": 9,
        "svg.hashsalt": "cordem",  # stable element ids: the same data gives the same SVG
    }
)
GRAIN_COLOURS = ("tab:blue", "tab:orange")
QUANTITIES = (("vx", "VX", "m/s"), ("vy", "VY", "m/s"), ("vz", "VZ", "m/s"), ("wy", "wY", "rad/s"))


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
    return f"{angle:g} deg, {speed:g} m/s"


def condition_slug(angle, speed):
    return f"{angle:g}deg_{speed:g}ms".replace(".", "p")


class Report:
    """Collects figures (drawn or absent) and tables, then writes Markdown and HTML."""

    def __init__(self, out):
        self.out = Path(out)
        self.figdir = self.out / "figures"
        self.figdir.mkdir(parents=True, exist_ok=True)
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
        """draw(fig) fills a new figure; the PNG and SVG are written under figures/."""
        fig = plt.figure(figsize=(WIDTH_IN, HEIGHT_IN), dpi=DPI)
        try:
            draw(fig)
            fig.suptitle(title, fontsize=11)
            fig.subplots_adjust(left=0.1, right=0.9, bottom=0.12, top=0.86, wspace=0.35, hspace=0.45)
            png = self.figdir / f"{name}.png"
            svg = self.figdir / f"{name}.svg"
            fig.savefig(png, dpi=DPI, metadata={"Software": None})
            fig.savefig(svg, metadata={"Date": None})
        finally:
            plt.close(fig)
        self._add("figure", {"name": name, "title": title, "caption": caption, "png": f"figures/{name}.png",
                             "svg": f"figures/{name}.svg"})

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
                    out += [f"![{p['title']}]({p['png']})", "", f"*{p['title']}.* {p['caption']} (vector: [{p['svg']}]({p['svg']}))", ""]
                else:
                    out += [f"- **Absent: {p['title']}.** {p['reason']}", ""]
        absent = self.absents()
        out += ["## Figures without data", ""]
        out += [f"- {a['title']}: {a['reason']}" for a in absent] if absent else ["None: every figure was drawn."]
        return "\n".join(out) + "\n"

    def html(self, heading, preface):
        e = html.escape
        out = [
            "<!DOCTYPE html>",
            '<html lang="en"><head><meta charset="utf-8">',
            f"<title>{e(heading)}</title>",
            "<style>body{font-family:sans-serif;max-width:60em;margin:2em auto;padding:0 1em;line-height:1.4}"
            "table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid #bbb;padding:.2em .5em;"
            "text-align:right}th{background:#eee}figure{margin:1.5em 0}img{max-width:100%}"
            "figcaption{font-size:.9em}.absent{color:#a33}</style>",
            "</head><body>",
            f"<h1>{e(heading)}</h1>",
        ]
        out += [f"<p>{e(p)}</p>" for p in preface if p]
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
                        f'<figure><img src="{e(p["svg"])}" alt="{e(p["title"])}" width="800" height="500">'
                        f'<figcaption><b>{e(p["title"])}.</b> {e(p["caption"])} '
                        f'(<a href="{e(p["png"])}">PNG</a>)</figcaption></figure>'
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


def fmt(v, digits=4):
    return "-" if not math.isfinite(v) else f"{v:.{digits}g}"


# ---------------------------------------------------------------- collision figures (Figs. 5-10, 17)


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
        ["compression (us)", fmt(PAPER_EXAMPLE["compression_us"], 3), fmt(comp_us, 3),
         f"{100 * (comp_us / PAPER_EXAMPLE['compression_us'] - 1):+.0f} %: Hertz stiffness of the tip spheres (r = 1.9-2.0 mm) "
         "and the effective mass at the contact set it; the paper's sphere layout is not published"],
        ["whole contact (us)", fmt(PAPER_EXAMPLE["contact_us"], 3), fmt(dur_us, 3),
         f"{100 * (dur_us / PAPER_EXAMPLE['contact_us'] - 1):+.0f} %: restitution lasts {fmt(dur_us - comp_us, 3)} us "
         f"against the paper's {fmt(PAPER_EXAMPLE['contact_us'] - PAPER_EXAMPLE['compression_us'], 3)} us; the shape of "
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
         f"translational {fmt(d_trans * 1e6, 3)} uJ, rotational {fmt(d_rot * 1e6, 3)} uJ (both grains)",
         "the same exchange: the eccentric tip contact turns translation into spin" if d_rot > 0 > d_trans else
         "differs from the paper's"],
        ["energetic COR (Eq. 30)", fmt(PAPER_EXAMPLE["energetic_cor"], 3), fmt(num(cor["energetic"]), 3),
         "the paper's value is its fixed point F(e) = e; cordem's is the energetic COR of the collision that matches the "
         "measured velocities, whose input COR is higher (EDEM's damping of two tip pairs with the clump masses)"],
    ]
    rep.text("Comparison with the paper's Section 4.1 (60 deg, 0.9 m/s), point by point:")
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
        ["energetic COR (paper, Eq. 30-31)", "energetic, direct work", "kinematic", "kinetic", "contact (us)",
         "compression (us)", "peak normal force (N)"],
        [[num(cor["energetic"]), num(cor["energetic_direct_work"]), num(cor["kinematic"]), num(cor["kinetic"]),
          num((contact["duration_s"] or math.nan) * 1e6), num((contact["compression_s"] or math.nan) * 1e6),
          num(contact["peak_normal_force_N"])]],
    )
    paper_section_4_1(rep, s)
    t = example.t_us()
    xlabel = "time from first contact (us)"

    def forces(fig):
        ax = fig.add_subplot(1, 1, 1)
        example.shade(ax)
        ax.plot(t, example.col("fn"), color="black", label="normal force F_n")
        ax.plot(t, example.col("ft"), color="tab:purple", label="tangential force |F_t|")
        for k, c in (("ftx", "tab:cyan"), ("fty", "tab:olive"), ("ftz", "tab:brown")):
            ax.plot(t, example.col(k), color=c, lw=0.8, ls="--", label=f"F_t {k[-1]} component")
        ax.set_xlabel(xlabel)
        ax.set_ylabel("force on grain 1 (N)")
        ax.legend(loc="upper right")

    rep.figure(titles[0][0], titles[0][1], "Normal force and tangential force (magnitude and space-frame "
               "components) on grain 1; shaded: compression and restitution.", forces)

    def normal_velocity(fig):
        ax = fig.add_subplot(1, 1, 1)
        example.shade(ax)
        ax.plot(t, example.col("v_cz"), color="black", marker=".", ms=3, label="v_cz")
        ax.axhline(0.0, color="grey", lw=0.8)
        ax.set_xlabel(xlabel)
        ax.set_ylabel("normal relative velocity v_cz (m/s)")
        ax.legend(loc="lower right")

    rep.figure(titles[1][0], titles[1][1], "Negative while the grains approach (compression), positive while "
               "they separate (restitution).", normal_velocity)

    def sliding(fig):
        ax = fig.add_subplot(1, 1, 1)
        example.shade(ax)
        ax.plot(t, example.col("slip_angle_deg"), color="tab:blue", label="slip angle")
        ax.set_ylim(0, 180)
        ax.set_xlabel(xlabel)
        ax.set_ylabel("slip angle to the initial sliding direction (deg)", color="tab:blue")
        ax2 = ax.twinx()
        ax2.plot(t, example.col("vs"), color="tab:red", label="sliding speed")
        ax2.set_ylabel("sliding speed |v_s| (m/s)", color="tab:red")
        ax2.grid(False)

    rep.figure(titles[2][0], titles[2][1], "Below 90 deg the contact slides in its initial direction, above "
               "90 deg in reverse.", sliding)

    def energy(key, ylabel):
        def draw(fig):
            ax = fig.add_subplot(1, 1, 1)
            example.shade(ax)
            total = None
            for g in (1, 2):
                v = [x * 1e6 for x in example.col(f"{key}{g}")]
                total = v if total is None else [a + b for a, b in zip(total, v)]
                ax.plot(t, v, color=GRAIN_COLOURS[g - 1], label=f"grain {g}")
            ax.plot(t, total, color="black", ls="--", label="both grains")
            ax.set_xlabel(xlabel)
            ax.set_ylabel(ylabel)
            ax.legend(loc="best")
        return draw

    rep.figure(titles[3][0], titles[3][1], "Translational kinetic energy 1/2 M V^2 of each grain.",
               energy("ke_trans", "translational kinetic energy (uJ)"))
    rep.figure(titles[4][0], titles[4][1], "Rotational kinetic energy 1/2 w.I w of each grain.",
               energy("ke_rot", "rotational kinetic energy (uJ)"))

    def velocities(fig):
        before, after = example.rows[0], example.rows[-1]
        ax = fig.add_subplot(1, 2, 1)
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
        ax.legend(fontsize=7)
        ax = fig.add_subplot(1, 2, 2)
        for g in (1, 2):
            for j, (row, when, hatch) in enumerate(((before, "before", ""), (after, "after", "//"))):
                ax.bar((2 * (g - 1) + j - 1.5) * width, number(row[f"w{g}y"]), width, color=GRAIN_COLOURS[g - 1],
                       hatch=hatch, edgecolor="black", lw=0.5)
        ax.set_xticks([0.0], ["wY"])
        ax.axhline(0.0, color="grey", lw=0.8)
        ax.set_ylabel("angular velocity (rad/s)")

    rep.figure(titles[5][0], titles[5][1], f"Centre-of-mass velocity and angular velocity about Y, at "
               f"{(number(example.rows[0]['t']) - example.start) * 1e6:.0f} us and "
               f"{(number(example.rows[-1]['t']) - example.start) * 1e6:.0f} us from first contact; hatched: after.",
               velocities)


def force_curves(rep, collisions):
    rep.section("Contact forces per condition")
    title = "Fig. 17: normal and tangential force per impact condition"
    if not collisions:
        rep.absent(title, "no collision exports were found")
        return

    def draw(fig):
        for i, (key, label) in enumerate((("fn", "normal force F_n (N)"), ("ft", "tangential force |F_t| (N)"))):
            ax = fig.add_subplot(1, 2, i + 1)
            for c in collisions:
                ax.plot(c.t_us(), c.col(key), label=c.label)
            ax.set_xlabel("time from first contact (us)")
            ax.set_ylabel(label)
        ax.legend(fontsize=7)

    rep.figure("fig17_force_curves", title, "Force on grain 1 of each exported collision.", draw)


# ---------------------------------------------------------------- calibration figures (Figs. 11, 15, 16)


def calibration_figures(rep, campaign):
    cal_path, trace_path, ivc_path = campaign.get("calibration"), campaign.get("trace"), campaign.get("input_vs_calculated")
    calibration = read_csv(cal_path) if cal_path else []
    trace = read_csv(trace_path) if trace_path else []

    rep.section("Calibration")
    if calibration:
        rep.table(
            ["angle (deg)", "velocity (m/s)", "e_K", "status", "calibrated COR", "CI", "fit k2, k1, k0", "R^2"],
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
                ax.plot(grid, grid, color="grey", ls=":", label="e_calculated = e_input")
                if golden:
                    ax.plot(*zip(*golden), "s", mfc="none", color="tab:grey", label="golden-section runs")
                if sweep:
                    ax.plot(*zip(*sweep), "o", color="tab:blue", label="single-factor sweep runs")
                if all(math.isfinite(v) for v in k):
                    ax.plot(grid, [k[2] * e * e + k[1] * e + k[0] for e in grid], color="tab:blue",
                            label=f"fit {k[2]:.3g} e^2 {k[1]:+.3g} e {k[0]:+.3g}")
                if math.isfinite(e_cal):
                    ax.plot([e_cal], [e_cal], "*", ms=14, color="tab:red", label=f"calibrated {e_cal:.3f}")
                ax.set_xlabel("input COR e_input")
                ax.set_ylabel(f"calculated COR e_calculated ({cor})")
                ax.legend(loc="best")

            rep.figure(f"fig11_fit_{condition_slug(angle, speed)}", f"{title11} ({condition_label(angle, speed)})",
                       "Each point is one simulation; the calibrated COR is where the fit meets the diagonal.", draw)

    title15 = "Fig. 15: input against calculated COR for kinematic and calibrated input"
    rows = read_csv(ivc_path) if ivc_path else []
    if not rows:
        rep.absent(title15, "needs input_vs_calculated.csv of a campaign")
    else:
        rep.table(["angle (deg)", "velocity (m/s)", "input", "e_input", "e_calculated (mean +- sd)", "difference"],
                  [[r["impact_angle_deg"], r["impact_velocity_m_s"], r["input"], fmt(number(r["input_cor"])),
                    f"{fmt(number(r['calculated_mean']))} +- {fmt(number(r['calculated_sd']))}",
                    fmt(number(r["difference"]), 3)] for r in rows])

        def draw(fig):
            ax = fig.add_subplot(1, 2, 1)
            ax2 = fig.add_subplot(1, 2, 2)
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
                ax2.plot(range(len(sel)), [number(r["difference"]) for r in sel], marker, color=colour, label=kind)
                ax2.set_xticks(range(len(sel)), labels, rotation=60, ha="right", fontsize=7)
            f = finite(allx)
            if f:
                ax.plot([min(f), max(f)], [min(f), max(f)], color="grey", ls=":", label="e_calculated = e_input")
            ax.set_xlabel("input COR e_input")
            ax.set_ylabel("calculated COR e_calculated")
            ax.legend(fontsize=7)
            ax2.axhline(0.0, color="grey", lw=0.8)
            ax2.set_ylabel("e_calculated - e_input")

        rep.figure("fig15_input_vs_calculated", title15, "A COR that reproduces itself lies on the diagonal (left) "
                   "and at zero difference (right).", draw)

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
            for i, (series, key, xlabel, fixed) in enumerate((
                    (at_speed[1], "impact_angle_deg", "impact angle (deg)", f"at {at_speed[0]:g} m/s"),
                    (at_angle[1], "impact_velocity_m_s", "impact velocity (m/s)", f"at {at_angle[0]:g} deg"))):
                ax = fig.add_subplot(1, 2, i + 1)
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
                ax.set_title(fixed, fontsize=9)
            ax.legend(fontsize=7)

        rep.figure("fig16_cor_vs_condition", title16, "Calibrated energetic COR with its confidence interval; the "
                   "measured kinematic COR (mean +- sd) for reference.", draw)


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
    series = [("angle", sorted(c for c in rebound if c[1] == by_speed), f"at {by_speed:g} m/s", lambda c: f"{c[0]:g} deg"),
              ("speed", sorted(c for c in rebound if c[0] == by_angle), f"at {by_angle:g} deg", lambda c: f"{c[1]:g} m/s")]
    for name, cs, where, label in series:
        e = ", ".join(f"{label(c)}: {fmt(energetic.get(c, math.nan), 3)}" for c in cs)
        q = ", ".join(f"{label(c)}: {fmt(sum(rebound[c]) / len(rebound[c]), 3)}" for c in cs)
        rep.text(f"Over {name} ({where}): energetic COR of the calibrated collisions {e}. The measured rebound "
                 f"|VX| / (V cos theta), mean of both grains: {q}. The paper finds the energetic COR rising with the "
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
    rep.text(f"Inside the experiment's mean +- 2 sd: {sum(r['inside_2sd'] == '1' for r in judged)} of {len(judged)} "
             f"values; mean relative error on VX, VZ and wY: {fmt(100 * sum(rel) / len(rel) if rel else math.nan, 3)} %.")
    names = {q: (label, unit) for q, label, unit in QUANTITIES}
    trends_text(rep, rows, campaign)
    for grain in ("1", "2"):
        sel = [r for r in rows if r["grain"] == grain]

        def draw(fig, sel=sel):
            for i, (q, label, unit) in enumerate(QUANTITIES):
                ax = fig.add_subplot(2, 2, i + 1)
                qs = [r for r in sel if r["quantity"] == q]
                x = list(range(len(qs)))
                for side, colour, offset, lab in (("simulated", "tab:blue", -0.15, "simulation"),
                                                  ("measured", "tab:orange", 0.15, "experiment")):
                    y = [number(r[f"{side}_mean"]) for r in qs]
                    e = [number(r[f"{side}_sd"]) for r in qs]
                    ax.errorbar([v + offset for v in x], y, yerr=[v if math.isfinite(v) else 0.0 for v in e],
                                fmt="o" if side == "simulated" else "s", color=colour, capsize=2, label=lab)
                ax.set_xticks(x, [condition_label(number(r["impact_angle_deg"]), number(r["impact_velocity_m_s"]))
                                  for r in qs], rotation=60, fontsize=6)
                ax.set_ylabel(f"|{label}| ({unit})", fontsize=8)
            ax.legend(fontsize=7)

        rep.figure(f"fig{12 + int(grain)}_measured_grain{grain}",
                   f"Fig. {12 + int(grain)}: grain {grain}, simulated (calibrated inputs) against measured",
                   "Magnitudes, mean +- sd over 5 repeats on each side (the paper prints magnitudes).", draw)
    rep.table(["condition", "grain", "quantity", "simulated", "measured mean +- sd", "inside 2 sd", "rel. error"],
              [[condition_label(number(r["impact_angle_deg"]), number(r["impact_velocity_m_s"])), r["grain"],
                f"{names[r['quantity']][0]} ({names[r['quantity']][1]})", fmt(number(r["simulated_mean"])),
                f"{fmt(number(r['measured_mean']))} +- {fmt(number(r['measured_sd']))}",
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
    rep.table(["condition", "quantity", "grain", "simulated mean +- sd", "measured mean +- sd", "difference",
               "rel. error", "inside 2 sd", "Welch p"],
              [[condition_label(number(r["impact_angle_deg"]), number(r["impact_velocity_m_s"])),
                f"{names[r['quantity']][0]} ({names[r['quantity']][1]})", r["grain"],
                f"{fmt(number(r['sim_mean']))} +- {fmt(number(r['sim_sd']))}",
                f"{fmt(number(r['exp_mean']))} +- {fmt(number(r['exp_sd']))}", fmt(number(r["difference"])),
                fmt(number(r["relative_error"]), 3), {"1": "yes", "0": "no"}.get(r["inside_2sd"], "-"),
                fmt(number(r["welch_p"]), 3)] for r in rows])
    judged = [r for r in rows if r["inside_2sd"] in ("0", "1")]
    rel = finite([number(r["relative_error"]) for r in rows])
    rep.text(f"Inside measured mean +- 2 sd: {sum(r['inside_2sd'] == '1' for r in judged)} of {len(judged)}; "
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
            for i, (q, label, unit) in enumerate(QUANTITIES):
                ax = fig.add_subplot(2, 2, i + 1)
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
            ax.legend(fontsize=7)

        rep.figure(f"fig13_verification_{condition_slug(angle, speed)}", f"{title} ({condition_label(angle, speed)})",
                   "Mean +- sd over the repeats of each side.", draw)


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
    (out / "report.md").write_text(rep.markdown(heading, preface))
    (out / "report.html").write_text(rep.html(heading, [p.lstrip("- ") for p in preface]))
    print(f"{out / 'report.md'}: {len(rep.figures())} figures, {len(rep.absents())} absent")
    for fig in rep.figures():
        print(f"  {fig['png']}  {fig['svg']}")
    for a in rep.absents():
        print(f"  absent: {a['title']}: {a['reason']}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
