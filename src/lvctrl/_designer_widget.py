"""The designer on screen: ipywidgets controls and live figures over a :class:`lvctrl._interactive.Designer`.

One figure of four views (the root locus with the closed-loop poles marked and labelled by
mode, the loop's Bode magnitude and phase with the margins, the transmissibility from the
Inert to the payload, the closed loop's least damping over the flight) on ipympl's
interactive canvas where ipympl is installed (a click on the root locus sets the loop
gain), else redrawn as an image; a slider for every parameter; the stability, margins,
frozen RMS and poles as text; "Fly" verifies the design on the full flight and shows the
result inline beside the baseline; "Save" writes the design file.

>>> s = slider_for("kp", 77.79)     # a positive gain: a log slider
>>> type(s).__name__, s.description
('FloatLogSlider', 'kp')
"""

from __future__ import annotations

import io
import math

import numpy as np

__all__ = ["build_widget", "slider_for"]


def slider_for(name: str, value: float, *, t_end_s: float = 90.0):
    """The control of one parameter: a log slider over a decade and a half either way for a
    positive number, linear ones for damping and the design instant, a number box for a
    number that is zero (a gain switched off has no scale to slide on)."""
    import ipywidgets as w

    style = {"description_width": "150px"}
    layout = w.Layout(width="440px")
    common = {"description": name, "continuous_update": False, "style": style, "layout": layout}
    if name in ("isolator_damping",) or name.endswith("damping_ratio"):
        return w.FloatSlider(value=value, min=0.0, max=0.95, step=0.0005, readout_format=".4f", **common)
    if name == "design_time_s":
        return w.FloatSlider(value=value, min=0.0, max=float(t_end_s), step=0.5, readout_format=".1f", **common)
    if value > 0:
        e = math.log10(value)
        span = 2.0 if name == "loop_gain" else 1.5
        return w.FloatLogSlider(value=value, base=10, min=e - span, max=e + span, step=0.01, readout_format=".4g",
                                **common)
    return w.FloatText(value=value, **{k: v for k, v in common.items() if k != "continuous_update"})


class _Views:
    """The four axes and their artists, updated in place from :class:`DesignerViews`."""

    def __init__(self, fig):
        self.fig = fig
        (self.ax_rl, self.ax_bode), (self.ax_tr, self.ax_fl) = fig.subplots(2, 2)
        self.ax_phase = self.ax_bode.twinx()
        self.branches, self.labels = [], []
        self.cl, = self.ax_rl.plot([], [], "s", mfc="none", color="k", ms=7, label="closed loop (the design)")
        self.ol, = self.ax_rl.plot([], [], "x", color="C3", ms=7, label="open-loop poles")
        self.mag, = self.ax_bode.semilogx([], [], color="C0", label="|L| dB")
        self.phase, = self.ax_phase.semilogx([], [], color="C1", lw=0.8, label="phase deg")
        self.marks = []
        self.tr, = self.ax_tr.loglog([], [], color="C0")
        self.fl, = self.ax_fl.plot([], [], "o-", color="C0", ms=3)
        self.ax_rl.set_title("root locus (click: loop gain)", fontsize=9)
        self.ax_rl.set_xlabel("real (1/s)", fontsize=8)
        self.ax_rl.set_ylabel("imag (rad/s)", fontsize=8)
        self.ax_bode.set_title("loop L broken at the actuator", fontsize=9)
        self.ax_bode.set_xlabel("Hz", fontsize=8)
        self.ax_tr.set_title("transmissibility |a_payload / a_inert|", fontsize=9)
        self.ax_tr.set_xlabel("Hz", fontsize=8)
        self.ax_fl.set_title("least closed-loop damping over the flight", fontsize=9)
        self.ax_fl.set_xlabel("flight time (s)", fontsize=8)
        for ax in (self.ax_rl, self.ax_bode, self.ax_tr, self.ax_fl):
            ax.grid(alpha=0.3)
            ax.tick_params(labelsize=7)
        self.ax_rl.legend(fontsize=7, loc="lower left")
        fig.tight_layout()

    def update(self, v) -> None:
        ax = self.ax_rl
        n = v.locus.shape[1]
        while len(self.branches) < n:
            self.branches.append(ax.plot([], [], lw=0.9, color="C0", alpha=0.8)[0])
        for i, line in enumerate(self.branches):
            line.set_data((v.locus[:, i].real, v.locus[:, i].imag) if i < n else ([], []))
        i1 = int(np.argmin(np.abs(v.locus_gains - 1.0))) if n else 0
        design = v.locus[i1] if n else np.array([])
        self.cl.set_data(design.real, design.imag)
        self.ol.set_data(v.locus[0].real if n else [], v.locus[0].imag if n else [])
        for t in self.labels:
            t.remove()
        self.labels = []
        for r in v.poles:  # each closed-loop pole labelled by the mode its branch starts from
            wn = 2 * math.pi * r.freq_hz
            im = wn * math.sqrt(max(0.0, 1 - r.damping_ratio ** 2))
            self.labels.append(ax.annotate(r.label, (r.real_rad_s, im), fontsize=7, xytext=(4, 4),
                                           textcoords="offset points"))
        if n:
            if v.dt_s:
                ax.set_xlim(-1.2, 1.2)
                ax.set_ylim(-1.2, 1.2)
            else:
                top = max(float(np.max(np.abs(v.locus[0].imag))) * 1.15, 1.0)
                ax.set_ylim(-top, top)
                ax.set_xlim(-min(0.3 * top, 2 * float(np.max(np.abs(v.locus[0].real))) + 50.0), 0.05 * top)
        self.mag.set_data(v.bode_hz, v.bode_db)
        self.phase.set_data(v.bode_hz, v.bode_deg)
        for m in self.marks:
            m.remove()
        self.marks = []
        for f in (v.margins.get("phase_crossover_hz"), v.margins.get("gain_crossover_hz")):
            if f is not None and np.isfinite(f):
                self.marks.append(self.ax_bode.axvline(f, color="C2", lw=0.8, ls="--"))
        finite = np.isfinite(v.bode_db)
        if finite.any():
            self.ax_bode.set_xlim(v.bode_hz[0], v.bode_hz[-1])
            lo, hi = float(np.min(v.bode_db[finite])), float(np.max(v.bode_db[finite]))
            self.ax_bode.set_ylim(max(lo, hi - 120) - 5, hi + 5)
            self.ax_phase.set_xlim(v.bode_hz[0], v.bode_hz[-1])
            self.ax_phase.set_ylim(-190, 190)
        self.tr.set_data(v.trans_hz, v.trans_payload)
        self.ax_tr.set_xlim(v.trans_hz[0], v.trans_hz[-1])
        self.ax_tr.set_ylim(max(1e-4, float(np.min(v.trans_payload)) / 2), float(np.max(v.trans_payload)) * 2)
        self.fl.set_data(v.flight_t_s, v.flight_min_damping)
        self.fl.set_color("C0" if np.all(v.flight_max_real < 0) else "C3")
        self.ax_fl.set_xlim(v.flight_t_s[0], v.flight_t_s[-1])
        lo = float(np.min(v.flight_min_damping))
        self.ax_fl.set_ylim(min(lo, 0.0) - 0.01, max(float(np.max(v.flight_min_damping)), 0.05) * 1.2)


def _ipympl_manager():
    """ipympl's ``new_figure_manager_given_figure``, imported without switching pyplot's
    backend: ipympl's package calls ``matplotlib.use(ipympl)`` when it finds matplotlib loaded,
    which would change (and close the figures of) the user's backend; it is imported with
    matplotlib out of its sight, so the designer's canvas is ipympl's and pyplot stays as it was."""
    import sys

    if "ipympl" not in sys.modules:
        mpl = sys.modules.pop("matplotlib", None)
        try:
            import ipympl  # noqa: F401
        finally:
            if mpl is not None:
                sys.modules["matplotlib"] = mpl
    from ipympl.backend_nbagg import new_figure_manager_given_figure

    return new_figure_manager_given_figure


def _png(fig) -> bytes:
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=90)
    return buf.getvalue()


def build_widget(designer):
    """The ipywidgets box of ``designer`` (module notes)."""
    import html

    import ipywidgets as w
    from matplotlib.figure import Figure

    fig = Figure(figsize=(8.0, 6.0), dpi=90)
    views = _Views(fig)
    views.update(designer.views)
    canvas, figure_box, redraw = _figure_box(fig)
    summary = w.HTML()
    status = w.HTML()

    def show_summary():
        summary.value = "<pre style='font-size:11px'>" + html.escape(designer.summary()) + "</pre>"
    show_summary()
    t_end = float(designer.vehicle.end_s)
    sliders = {name: slider_for(name, value, t_end_s=min(t_end, 90.0)) for name, value in designer.params.items()}
    busy = {"on": False}

    def on_change(change):
        if busy["on"]:
            return
        name = change["owner"].description
        try:
            designer.set(**{name: change["new"]})
            status.value = f"<span style='color:#555'>updated in {1e3 * designer.views.compute_s:.0f} ms</span>"
        except (ValueError, ArithmeticError) as err:
            status.value = f"<span style='color:#b00'>{html.escape(str(err))}</span>"
            busy["on"] = True
            change["owner"].value = change["old"]
            busy["on"] = False

    for s in sliders.values():
        s.observe(on_change, names="value")

    def on_views(v):
        views.update(v)
        redraw()
        show_summary()
        busy["on"] = True
        for name, s in sliders.items():  # a click changes the loop gain: its slider follows
            if s.value != designer.params[name]:
                s.value = designer.params[name]
        busy["on"] = False
    designer.on_update(on_views)
    if canvas is not None:
        def on_click(event):
            if event.inaxes is views.ax_rl and event.xdata is not None:
                try:
                    designer.click(complex(event.xdata, event.ydata))
                except (ValueError, ArithmeticError) as err:
                    status.value = f"<span style='color:#b00'>{html.escape(str(err))}</span>"
        canvas.mpl_connect("button_press_event", on_click)
    out = w.Output()
    fly, save, path = _fly_and_save(designer, out, status)
    controls = w.VBox(list(sliders.values()) + [w.HBox([fly, save, path]), status, summary])
    box = w.VBox([w.HBox([controls, figure_box]), out])
    box.designer, box.views, box.sliders, box.fly_button, box.save_button = designer, views, sliders, fly, save
    box.output, box.status = out, status
    return box


def _figure_box(fig):
    """``(canvas, box, redraw)`` of the designer's figure: under ipympl an interactive canvas,
    updated in place and clickable; else (canvas None) the figure as an image, redrawn."""
    import ipywidgets as w

    try:
        import warnings

        new_figure_manager_given_figure = _ipympl_manager()
        with warnings.catch_warnings():  # ipympl's toolbar passes traitlets an old-style argument
            warnings.simplefilter("ignore", DeprecationWarning)
            canvas = new_figure_manager_given_figure(id(fig), fig).canvas
        canvas.header_visible = False
        canvas.toolbar_visible = False
        return canvas, canvas, canvas.draw_idle
    except ImportError:
        image = w.Image(value=_png(fig), format="png")

        def redraw():
            image.value = _png(fig)
        return None, image, redraw


def _fly_and_save(designer, out, status):
    """The designer's "Fly" and "Save design" buttons and the file name box: flying prints
    the verification report and its figures into ``out``; saving writes the design file and
    says so (or why not) in ``status``."""
    import html

    import ipywidgets as w

    fly = w.Button(description="Fly (full flight)", button_style="primary")
    path = w.Text(value=f"{designer.design.name}.toml", description="file", layout=w.Layout(width="300px"))
    save = w.Button(description="Save design")

    def on_fly(_):
        from IPython.display import Image

        out.outputs = ()
        out.append_stdout("flying 0-90 s ...\n")
        r = designer.fly()
        out.outputs = ()
        out.append_stdout(r.report() + "\n")
        import warnings

        with warnings.catch_warnings():  # under ipympl, pyplot's figures warn as above
            warnings.simplefilter("ignore", DeprecationWarning)
            figures = r.plot()
        import matplotlib.pyplot as plt

        for f in figures.values():
            out.append_display_data(Image(data=_png(f)))
            plt.close(f)
    fly.on_click(on_fly)

    def on_save(_):
        try:
            written = designer.save(path.value)
            status.value = f"wrote {html.escape(str(written))}"
        except (OSError, ValueError) as err:
            status.value = f"<span style='color:#b00'>{html.escape(str(err))}</span>"
    save.on_click(on_save)
    return fly, save, path
