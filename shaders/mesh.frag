#version 330 core
// simple lit shading: ambient + two-sided lambert from a key and a fill light, plus the
// body id into the second colour attachment
in vec3 v_p_W;
in vec3 v_n_W;

uniform vec4 u_rgba;
uniform uint u_body_id;
uniform vec3 u_eye_W;
uniform vec3 u_light_dir_W;  // direction the key light travels, world
uniform float u_ambient;
uniform bool u_shade;  // false: flat colour (masks, debugging)

layout(location = 0) out vec4 out_rgba;
layout(location = 1) out uint out_body_id;

void main() {
  vec3 rgb = u_rgba.rgb;
  if (u_shade) {
    vec3 n = normalize(v_n_W);
    // face the viewer so back faces of open meshes are lit too
    if (dot(n, u_eye_W - v_p_W) < 0.0) n = -n;
    float key = max(dot(n, -normalize(u_light_dir_W)), 0.0);
    float fill = max(dot(n, normalize(u_eye_W - v_p_W)), 0.0);
    rgb = u_rgba.rgb * clamp(u_ambient + 0.65 * key + 0.25 * fill, 0.0, 1.0);
  }
  out_rgba = vec4(rgb, u_rgba.a);
  out_body_id = u_body_id;
}
