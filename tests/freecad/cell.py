"""The test cell, drawn in FreeCAD from primitives as a user models it (tools/make_freecad_cells.py):
tool models are ``App::Part``s holding a cylinder and a ``Part::Vertex``; the wall is a box
``Box`` labelled ``wall``, filed in a folder of the tree. Imported by the scenarios that freecadcmd
and FreeCAD's GUI run."""

import FreeCAD as App  # noqa: N813

DOWN = App.Rotation(App.Vector(0, 1, 0), 180)


def tool_model(doc, label, at):
    part = doc.addObject("App::Part", label)
    part.Label = label
    body = doc.addObject("Part::Cylinder", f"{label}_body")
    body.Radius, body.Height = 15, 60
    point = doc.addObject("Part::Vertex", f"{label}_point")
    part.addObject(body)
    part.addObject(point)
    part.Placement = App.Placement(App.Vector(*at), DOWN)
    return part


def build(doc):
    """step_1 and step_2 on one side of a wall: the cell passes. ``(step_1, step_2, wall)``."""
    step1 = tool_model(doc, "step_1", (350, -150, 250))
    step2 = tool_model(doc, "step_2", (350, -60, 250))
    wall = doc.addObject("Part::Box", "Box")
    wall.Label = "wall"
    wall.Length, wall.Width, wall.Height = 200, 20, 230
    wall.Placement = App.Placement(App.Vector(250, -10, 0), App.Rotation())
    folder = doc.addObject("App::DocumentObjectGroup", "Obstacles")  # a folder of the tree, as users file things
    folder.addObject(wall)
    doc.recompute()
    return step1, step2, wall


def behind_the_wall(step):
    """Move a tool model to the wall's other side: the joint move to it goes through the wall."""
    step.Placement = App.Placement(App.Vector(350, 150, 250), DOWN)
    step.Document.recompute()
