(The display frame of paths/frame.json as a CAM post-processor writes it:)
(100 mm x 60 mm, 5 mm corner radii, from the middle of the bottom edge counter-clockwise.)
G21 G17 G90 (millimetres, XY plane, absolute)
G0 X250 Y-30 (to the start, not dispensing)
G1 X295 Y-30 F1200
G3 X300 Y-25 I0 J5
G1 Y25
G3 X295 Y30 I-5 J0
G1 X205
G3 X200 Y25 I0 J-5
G1 Y-25
G3 X205 Y-30 I5 J0
M30
