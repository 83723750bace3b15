"""The design wing: design files, the controller registry, controllers on python-control
and frozen-time analysis.

Imports the flight and model wings.

Its vocabulary (``from lvctrl.design import Design, build_controller``): the design file's
parts, the controllers on python-control, frozen-time analysis and the controller as C code.
The verbs are at the top, each there only:
:func:`lvctrl.load_design <lvctrl.design._controllers.load_design>`,
:func:`lvctrl.save_design <lvctrl.design._controllers.save_design>` and
:func:`lvctrl.schedule_design <lvctrl.design._analysis.schedule_design>`.

>>> from lvctrl.design import build_controller, shipped_design, stability_margins
>>> d = shipped_design("pid_32hz")
>>> build_controller(d).input_labels
['a_payload_m_s2']
>>> round(stability_margins(d)["phase_margin_deg"], 1)
76.2
"""

from .._lazy import lazy_names

#: the wing's vocabulary: name -> (module, attribute), imported on first use
_NAMES = {
    "Design": ("_files", "Design"),
    "IsolatorSpec": ("_parts", "IsolatorSpec"),
    "SensorSpec": ("_parts", "SensorSpec"),
    "ActuatorSpec": ("_parts", "ActuatorSpec"),
    "LateralControl": ("_parts", "LateralControl"),
    "PPFFilter": ("_specs", "PPFFilter"),
    "PIDSpec": ("_specs", "PIDSpec"),
    "PPFSpec": ("_specs", "PPFSpec"),
    "LQGSpec": ("_specs", "LQGSpec"),
    "StateSpaceSpec": ("_specs", "StateSpaceSpec"),
    "controller_type": ("_registry", "controller_type"),
    "pid_realization": ("_registry", "pid_realization"),
    "ppf_realization": ("_registry", "ppf_realization"),
    "with_washout": ("_registry", "with_washout"),
    "shipped_design": ("_controllers", "shipped_design"),
    "build_controller": ("_controllers", "build_controller"),
    "controller_realization": ("_controllers", "controller_realization"),
    "design_plant": ("_controllers", "design_plant"),
    "closed_loop": ("_controllers", "closed_loop"),
    "isolator_stiffness": ("_controllers", "isolator_stiffness"),
    "stability_margins": ("_frozen", "stability_margins"),
    "frozen_rms": ("_frozen", "frozen_rms"),
    "static_force": ("_frozen", "static_force"),
    "lateral_report": ("_analysis", "lateral_report"),
    "static_text": ("_analysis", "static_text"),
    "loop_transfer": ("_frozen", "loop_transfer"),
    "place_ppf": ("_controllers", "place_ppf"),
    "ppf_normalised_gain": ("_controllers", "ppf_normalised_gain"),
    "margins_text": ("_margins", "margins_text"),
    "interface_loop": ("_interface", "interface_loop"),
    "InterfaceLoop": ("_interface", "InterfaceLoop"),
    "tune_pid": ("_analysis", "tune_pid"),
    "robustness": ("_analysis", "robustness"),
    "pole_table": ("_frozen", "pole_table"),
    "transmissibility": ("_frozen", "transmissibility"),
    "design_report": ("_analysis", "design_report"),
    "ControllerSchedule": ("_schedule", "ControllerSchedule"),
    "SchedulePoint": ("_schedule", "SchedulePoint"),
    "export_c": ("_export", "export_c"),
    "discrete_controller": ("_export", "discrete_controller"),
}

__getattr__, __dir__, __all__ = lazy_names(__name__, _NAMES)
del lazy_names  # a face offers its vocabulary, not its tools
