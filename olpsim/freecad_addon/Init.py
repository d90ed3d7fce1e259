# olpsim add-on for FreeCAD: run by FreeCAD at start (also freecadcmd). The API is the package
# olpsim_freecad (this folder is on FreeCAD's sys.path); it never imports olpsim (docs/freecad.md).
