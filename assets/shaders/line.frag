// Wide lines, stage 3: colour, with dashes cut every u_dash world units (0 = solid).
#version 330 core
in vec4 f_color;
in float f_dist;
uniform float u_dash;
out vec4 o_color;
void main() {
  if (u_dash > 0.0 && fract(f_dist / u_dash) > 0.55) discard;
  o_color = f_color;
}
