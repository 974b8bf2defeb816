"""The report's section builders, one module each, and their order.

Each builder takes a :class:`~tracksusp.report.blocks.ReportContext` and returns a
:class:`~tracksusp.report.blocks.Section`; it computes with the public API, records the numbers
it shows in ``ctx.metrics`` (so a test can check them against the API) and adds text, tables
and figures. To add a section, write a module here and add it to :data:`SECTIONS`.
"""

from tracksusp.report.sections.active import active_section
from tracksusp.report.sections.assumptions import assumptions_section
from tracksusp.report.sections.fidelity import fidelity_section
from tracksusp.report.sections.frequency import frequency_section
from tracksusp.report.sections.nrmm import nrmm_section
from tracksusp.report.sections.paper import paper_section
from tracksusp.report.sections.ride import ride_section
from tracksusp.report.sections.robustness import robustness_section
from tracksusp.report.sections.semiactive import semiactive_section
from tracksusp.report.sections.vehicle import vehicle_section

__all__ = ["SECTIONS"]

#: Section builders in report order (name -> builder).
SECTIONS = {
    "vehicle": vehicle_section,
    "paper": paper_section,
    "frequency": frequency_section,
    "ride": ride_section,
    "nrmm": nrmm_section,
    "fidelity": fidelity_section,
    "active": active_section,
    "semiactive": semiactive_section,
    "robustness": robustness_section,
    "assumptions": assumptions_section,
}
