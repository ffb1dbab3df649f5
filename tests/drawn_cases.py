"""Drawn cases of the soundness family (``tests/property/test_soundness.py``) that tests and
``docs/planning.md`` take apart: items 6, 7 and 10 of a 2,000-case run
(``PUSHPLAN_SOUNDNESS_CASES=2000``), frictionless plans that the paper's method and the
six-model check handed out and supports outside that family send off the part. Point
fingers, μ_c = 0; lengths in mm, angles in radians."""

from __future__ import annotations

from typing import Any

from pushplan.part import Part
from pushplan.planning import PushPlan, plan_push
from pushplan.tool import Tool


def planned(case: dict[str, Any]) -> tuple[Part, PushPlan]:
    """The case's part and its plan by the paper's method (``plan_push``, unchecked)."""
    part = Part(case["outline"], case["com"])
    tool = Tool(case["finger_n"], case["finger_m"], 0.0)
    return part, plan_push(part, tool, case["pose"], case["uncertainty"], mu_contact=0.0,
                           target=case["target"])


#: Item 6: corner 4, α = 128.8°, finger M strikes first; `analytic`, scale 1.48.
ITEM6 = dict(
    outline=[(40.533568300339404, 11.533464613610702), (10.856888786415617, 30.21246262228192),
             (-8.70817929403181, 34.91342638222832), (-31.840745853666505, 43.98951999192546),
             (-46.161207385393666, 2.472546680868471),
             (-15.369908406716325, -46.44570266950639),
             (31.285718315433137, -26.238047249995915)],
    com=(-20.858505439450262, -14.75205958977039),
    finger_n=(-19.03825935, 0.0), finger_m=(19.03825935, 3.46511751),
    pose=(30.45110145981704, -92.7443410879325, -0.40165763721133896),
    uncertainty=(0.9708360489833967, 1.755878743288564, 0.024738899166757818),
    target=-0.1560474956077954)

#: Item 7: corner 3, α = 133.4°, finger N strikes first; `analytic`, scale 2.08.
ITEM7 = dict(
    outline=[(-11.354256757917836, 19.48080161596803), (-16.368314036267552, 21.08791869112985),
             (-24.107428525803453, 15.259121873278785), (5.355685963727518, -23.839386116102876),
             (25.50270595846671, -26.11321098867088)],
    com=(-1.1143065328497137, -0.9027504725578304),
    finger_n=(-25.326681950683245, 0.0), finger_m=(25.326681950683245, -1.3965169370974593),
    pose=(101.35361963835288, -12.072812246415111, 0.6064657473479573),
    uncertainty=(1.018556875570421, 1.2469592843901944, 0.12708628884099907),
    target=0.36288938731939757)

#: Item 10: corner 3, α = 125.6°, finger M strikes first; `analytic`, scale 1.42, Fig. 11
#: `may-fail` (the CoM leaves the contact normals' inner half-planes in stage 3).
ITEM10 = dict(
    outline=[(27.37145381973792, -17.421432348641943), (4.035971982622482, 32.193380056151916),
             (-4.801242666806752, 32.08817318170026), (-29.532015526097773, 13.437367608675205),
             (-28.823776300412156, -14.896063542699869), (22.36647252489268, -23.504120831836588),
             (25.639888872773913, -19.882124833029245)],
    com=(5.435079250287124, -2.492174188770875),
    finger_n=(-20.522574749727823, 0.0), finger_m=(20.522574749727823, -3.4307890223416058),
    pose=(49.67923460129461, -194.4467802748901, 2.8357479214697072),
    uncertainty=(1.0896306921610903, 0.6629042218600374, 0.0928683980723087),
    target=2.47043184347558)
