# The soccer field (control/world/field_model.hpp): the TeenSize field of the Humanoid League,
# 9 x 6 m inside the lines, both goals the same colour. Every key is required and checked at load
# time (control/world/field_loader.cpp). Field frame: origin at the centre spot, x towards the
# opponent goal, y to the left, z up; the landmarks (corners, T-junctions, X-crossings, penalty
# marks, goal posts) follow from these dimensions.
length_m: 9.0                # touchline length, goal line to goal line
width_m: 6.0                 # goal line length, touchline to touchline
line_width_m: 0.05
goal_width_m: 2.6            # between the inner sides of the posts (post centres at +-goal_width/2)
goal_depth_m: 0.6
goal_height_m: 1.8
goal_post_diameter_m: 0.1
goal_area_depth_m: 1.0       # from the goal line into the field
goal_area_width_m: 5.0       # along the goal line (2016+ rules; NimbRo's 2013 code had 4.5)
penalty_mark_distance_m: 2.1 # from the goal line
centre_circle_radius_m: 0.75
border_strip_m: 0.7          # carpet outside the lines
