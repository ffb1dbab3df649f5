"""Parts from CAD: a flat drawing (DXF, SVG) or a solid mesh (STL, OBJ, PLY) as a part.

A drawing's closed loops become the part: the largest is the outline, the loops inside it
are holes (round loops, such as a DXF ``CIRCLE``, the part file's round holes; any other
shape a cut-out that the centre of mass accounts for). Curves are flattened to polylines
whose vertices lie on the curve and whose chords stay within the chord tolerance of it
(``docs/cad.md`` bounds the centre-of-mass error this gives). A mesh rests on a flat face;
its outline is the section at the finger height and its centre of mass comes from its
volume, projected on the support plane.

Each format is read by its own library, imported only here and only when such a file is
read: ezdxf (DXF), svgelements (SVG), trimesh (meshes), with shapely checking the loops
(``pip install 'pushplan[cad]'``). Every error names the file and the entity (``LINE #2A
(layer 0)``, ``<circle id='h1'>``, ``face 12``) and what was expected, as a
:class:`~pushplan.errors.FileFormatError`; an option's error names the option.

All lengths here are millimetres; the drawing's unit comes from the file (DXF ``$INSUNITS``,
an SVG's ``width``/``height``) or from ``units``.

The package holds one module per concept, all re-exported here:

- :mod:`.drawing`: :class:`Drawing` (the result), the units and chord tolerances, the
  readers' helpers;
- :mod:`.flatten`: curves to polylines (:func:`arc_steps`, :func:`flatten_arc`,
  :func:`bezier_steps`, DXF bulges);
- :mod:`.loops`: the drawing's curves chained into loops, checked, and sorted into the
  outline and its holes;
- :mod:`.dxf`, :mod:`.svg`, :mod:`.mesh`: one reader per format (ezdxf, svgelements,
  trimesh);
- :mod:`.read`: :func:`read_drawing`, the options checked and the format's reader picked;
- :mod:`.plate`: the part and the part file a drawing gives (:func:`drawing_part`,
  :func:`part_document`, :func:`source_comment`).
"""

from __future__ import annotations

from .drawing import CAD_SUFFIXES, DEFAULT_CHORD_TOL, MIN_CHORD_TOL, UNITS_MM, Drawing
from .flatten import arc_steps, bezier_steps, flatten_arc
from .plate import drawing_part, part_document, source_comment
from .read import PathLike as PathLike  # the type of a file name, as read_drawing takes it
from .read import read_drawing

__all__ = ["CAD_SUFFIXES", "UNITS_MM", "DEFAULT_CHORD_TOL", "MIN_CHORD_TOL", "Drawing",
           "read_drawing", "flatten_arc", "arc_steps", "bezier_steps", "drawing_part",
           "part_document", "source_comment"]
