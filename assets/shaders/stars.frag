#version 330 core
in float v_brightness;
out vec4 o_color;
void main() {
  o_color = vec4(vec3(0.85, 0.9, 1.0) * v_brightness, 1.0);
}
