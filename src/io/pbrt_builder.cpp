#include "io/pbrt_builder.h"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "core/error.h"
#include "io/pbrt_spectrum.h"

namespace fs = std::filesystem;

namespace tray {

namespace {

bool same_matrix(const Transform& a, const Transform& b) {
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      if (a.matrix()(i, j) != b.matrix()(i, j)) return false;
  return true;
}

// pbrt's LookAt: the world-to-camera transform of a camera at `eye` looking at `target`, with
// camera +x = normalize(up x dir) and +y = dir x right (pbrt's cross product and axes).
Transform pbrt_look_at(const Directive& d) {
  const auto& v = d.numbers;
  double eye[3] = {v[0], v[1], v[2]}, dir[3] = {v[3] - v[0], v[4] - v[1], v[5] - v[2]}, up[3] = {v[6], v[7], v[8]};
  auto norm = [](double* a) {
    double l = std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
    if (!(l > 0)) return false;
    for (int i = 0; i < 3; ++i) a[i] /= l;
    return true;
  };
  auto cross = [](const double* a, const double* b, double* r) {
    r[0] = a[1] * b[2] - a[2] * b[1];
    r[1] = a[2] * b[0] - a[0] * b[2];
    r[2] = a[0] * b[1] - a[1] * b[0];
  };
  if (!norm(dir)) pbrt_error(d.loc, "LookAt: the eye and the point looked at coincide");
  if (!norm(up)) pbrt_error(d.loc, "LookAt: the up vector has zero length");
  double right[3], new_up[3];
  cross(up, dir, right);
  if (!norm(right)) pbrt_error(d.loc, "LookAt: the up vector is parallel to the viewing direction");
  cross(dir, right, new_up);
  Matrix4 world_from_camera = Matrix4::identity(), camera_from_world = Matrix4::identity();
  for (int i = 0; i < 3; ++i) {
    world_from_camera.m[i][0] = right[i];
    world_from_camera.m[i][1] = new_up[i];
    world_from_camera.m[i][2] = dir[i];
    world_from_camera.m[i][3] = eye[i];
    camera_from_world.m[0][i] = right[i];
    camera_from_world.m[1][i] = new_up[i];
    camera_from_world.m[2][i] = dir[i];
  }
  for (int r = 0; r < 3; ++r) {
    const double* axis = r == 0 ? right : r == 1 ? new_up : dir;
    camera_from_world.m[r][3] = -(axis[0] * eye[0] + axis[1] * eye[1] + axis[2] * eye[2]);
  }
  return Transform(camera_from_world, world_from_camera);
}

}  // namespace

PbrtBuilder::PbrtBuilder(std::string main_folder, PbrtDiagnostics& diag) : m_main_folder(std::move(main_folder)), m_diag(diag) {
  // pbrt's defaults where they differ from tray's.
  m_scene.settings.width = 1280;
  m_scene.settings.height = 720;
  m_scene.settings.spp = 16;
  m_scene.settings.max_depth = 5;
  m_scene.settings.filter.kind = FilterKind::kGaussian;  // radius 1.5, sigma 0.5
  m_scene.settings.filter.radius = Vec2(1.5f, 1.5f);
}

const PbrtBuilder::Entry PbrtBuilder::kDirectives[] = {
    {"Identity", &PbrtBuilder::transform_directive, false, true},
    {"Translate", &PbrtBuilder::transform_directive, false, true},
    {"Scale", &PbrtBuilder::transform_directive, false, true},
    {"Rotate", &PbrtBuilder::transform_directive, false, true},
    {"LookAt", &PbrtBuilder::transform_directive, false, true},
    {"Transform", &PbrtBuilder::transform_directive, false, true},
    {"ConcatTransform", &PbrtBuilder::transform_directive, false, true},
    {"CoordinateSystem", &PbrtBuilder::coordinate_system, false, true},
    {"CoordSysTransform", &PbrtBuilder::coordinate_system, false, true},
    {"ActiveTransform", &PbrtBuilder::transform_directive, false, true},
    {"TransformTimes", &PbrtBuilder::transform_directive, false, true},
    {"TransformBegin", &PbrtBuilder::attribute_begin, false, true},
    {"TransformEnd", &PbrtBuilder::attribute_end, false, true},
    {"AttributeBegin", &PbrtBuilder::attribute_begin, false, true},
    {"AttributeEnd", &PbrtBuilder::attribute_end, false, true},
    {"Attribute", &PbrtBuilder::attribute, false, true},
    {"ColorSpace", &PbrtBuilder::color_space, false, true},
    {"Option", &PbrtBuilder::option, false, true},
    {"MakeNamedMedium", &PbrtBuilder::make_named_medium, false, true},
    {"MediumInterface", &PbrtBuilder::medium_interface, false, true},
    {"Camera", &PbrtBuilder::camera, false},
    {"Film", &PbrtBuilder::film, false},
    {"Sampler", &PbrtBuilder::sampler, false},
    {"Integrator", &PbrtBuilder::integrator, false},
    {"PixelFilter", &PbrtBuilder::pixel_filter, false},
    {"Accelerator", &PbrtBuilder::accelerator, false},
    {"WorldBegin", &PbrtBuilder::world_begin, false},
    {"WorldEnd", &PbrtBuilder::world_end, true},
    {"ReverseOrientation", &PbrtBuilder::reverse_orientation, true},
    {"Material", &PbrtBuilder::material, true},
    {"MakeNamedMaterial", &PbrtBuilder::make_named_material, true},
    {"NamedMaterial", &PbrtBuilder::named_material, true},
    {"Texture", &PbrtBuilder::texture, true},
    {"LightSource", &PbrtBuilder::light_source, true},
    {"AreaLightSource", &PbrtBuilder::area_light_source, true},
    {"Shape", &PbrtBuilder::shape, true},
    {"ObjectBegin", &PbrtBuilder::object_begin, true},
    {"ObjectEnd", &PbrtBuilder::object_end, true},
    {"ObjectInstance", &PbrtBuilder::object_instance, true},
};

void PbrtBuilder::check_block(const Directive& d, const Entry& e) {
  if (e.anywhere) return;
  if (e.world && !m_in_world) pbrt_error(d.loc, fmt::format("{} is only allowed after WorldBegin", d.name));
  if (!e.world && m_in_world) pbrt_error(d.loc, fmt::format("{} is not allowed after WorldBegin", d.name));
}

void PbrtBuilder::directive(Directive& d) {
  for (const Entry& e : kDirectives) {
    if (e.name != d.name) continue;
    check_block(d, e);
    (this->*e.handler)(d);
    return;
  }
  m_diag.warn(d.loc, fmt::format("{} is not supported and was ignored", d.name));
}

std::string PbrtBuilder::resolve_path(const std::string& file, const FileLoc& loc) const {
  fs::path p(file);
  if (p.is_absolute()) return p.string();
  fs::path local = (fs::path(loc.name()).parent_path() / p).lexically_normal();
  if (fs::exists(local)) return local.string();
  fs::path main = (fs::path(m_main_folder) / p).lexically_normal();
  if (fs::exists(main)) return main.string();
  return local.string();
}

// ---- Transforms

void PbrtBuilder::apply(const Transform& t, bool concat) {
  if (m_gs.active_start) m_gs.ctm = concat ? m_gs.ctm * t : t;
  if (m_gs.active_end) m_gs.ctm_end = concat ? m_gs.ctm_end * t : t;
}

void PbrtBuilder::transform_directive(Directive& d) {
  const auto& v = d.numbers;
  try {
    if (d.name == "Identity") {
      apply(Transform(), false);
    } else if (d.name == "Translate") {
      apply(Transform::translate(Vec3(float(v[0]), float(v[1]), float(v[2]))), true);
    } else if (d.name == "Scale") {
      Matrix4 m = Matrix4::identity(), inv = Matrix4::identity();
      for (int i = 0; i < 3; ++i) {
        if (v[size_t(i)] == 0) pbrt_error(d.loc, "Scale by zero: the transform would be singular");
        m.m[i][i] = v[size_t(i)];
        inv.m[i][i] = 1.0 / v[size_t(i)];
      }
      apply(Transform(m, inv), true);
    } else if (d.name == "Rotate") {
      apply(Transform::rotate(float(v[0]), Vec3(float(v[1]), float(v[2]), float(v[3]))), true);
    } else if (d.name == "LookAt") {
      apply(pbrt_look_at(d), true);
    } else if (d.name == "Transform" || d.name == "ConcatTransform") {
      // The 16 numbers are the matrix column by column (the translation comes last).
      Matrix4 m;
      for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) m.m[i][j] = v[size_t(j * 4 + i)];
      apply(Transform(m), d.name == "ConcatTransform");
    } else if (d.name == "ActiveTransform") {
      const std::string& w = d.strings[0];
      if (w == "StartTime") {
        m_gs.active_start = true;
        m_gs.active_end = false;
      } else if (w == "EndTime") {
        m_gs.active_start = false;
        m_gs.active_end = true;
      } else if (w == "All") {
        m_gs.active_start = m_gs.active_end = true;
      } else {
        pbrt_error(d.loc, fmt::format("ActiveTransform expects StartTime, EndTime or All, not '{}'", w));
      }
    } else if (d.name == "TransformTimes") {
      m_diag.warn(d.loc, "TransformTimes: motion blur is not supported; shapes stay at their start transform");
    }
  } catch (const std::domain_error& e) {
    pbrt_error(d.loc, fmt::format("{}: {}", d.name, e.what()));
  }
}

void PbrtBuilder::coordinate_system(Directive& d) {
  const std::string& name = d.strings[0];
  if (d.name == "CoordinateSystem") {
    m_coordinate_systems[name] = m_gs.ctm;
    return;
  }
  auto it = m_coordinate_systems.find(name);
  if (it == m_coordinate_systems.end()) {
    m_diag.warn(d.loc, fmt::format("CoordSysTransform: no coordinate system named \"{}\"; ignored", name));
    return;
  }
  m_gs.ctm = m_gs.ctm_end = it->second;
}

// ---- Attributes

void PbrtBuilder::attribute_begin(Directive& d) {
  m_stack.push_back(m_gs);
  m_stack_kind.push_back(d.name == "TransformBegin" ? 't' : 'a');
}

void PbrtBuilder::attribute_end(Directive& d) {
  bool transform_only = d.name == "TransformEnd";
  if (m_stack.empty() || m_stack_kind.back() == 'i' || m_stack_kind.back() == 'o') {
    m_diag.warn(d.loc, fmt::format("{} without a matching {}Begin was ignored", d.name, transform_only ? "Transform" : "Attribute"));
    return;
  }
  char kind = m_stack_kind.back();
  if ((kind == 't') != transform_only)
    m_diag.warn(d.loc, fmt::format("{} closes a {}", d.name, kind == 't' ? "TransformBegin" : "AttributeBegin"));
  if (kind == 't') {
    // TransformBegin saved only the transform.
    m_gs.ctm = m_stack.back().ctm;
    m_gs.ctm_end = m_stack.back().ctm_end;
    m_gs.active_start = m_stack.back().active_start;
    m_gs.active_end = m_stack.back().active_end;
  } else {
    m_gs = std::move(m_stack.back());
  }
  m_stack.pop_back();
  m_stack_kind.pop_back();
}

void PbrtBuilder::attribute(Directive& d) {
  const std::string& target = d.strings[0];
  if (target != "shape" && target != "light" && target != "material" && target != "medium" && target != "texture")
    pbrt_error(d.loc, fmt::format("Attribute: unknown target \"{}\" (expected shape, light, material, medium or texture)", target));
  auto& list = m_gs.attributes.edit(target);
  for (Param& p : d.params.params) {
    auto it = std::find_if(list.begin(), list.end(), [&](const Param& q) { return q.name == p.name; });
    if (it != list.end())
      *it = std::move(p);
    else
      list.push_back(std::move(p));
  }
}

void PbrtBuilder::begin_import(const FileLoc&) {
  m_stack.push_back(m_gs);
  m_stack_kind.push_back('i');
}

void PbrtBuilder::end_import(const FileLoc& loc) {
  while (!m_stack.empty() && m_stack_kind.back() != 'i') {
    m_diag.warn(loc, "the imported file leaves an AttributeBegin open; it is closed at the end of the file");
    m_stack.pop_back();
    m_stack_kind.pop_back();
  }
  if (m_stack.empty()) return;
  m_gs = std::move(m_stack.back());
  m_stack.pop_back();
  m_stack_kind.pop_back();
}

void PbrtBuilder::reverse_orientation(Directive&) { m_gs.reverse_orientation = !m_gs.reverse_orientation; }

void PbrtBuilder::world_begin(Directive& d) {
  m_in_world = true;
  m_world_seen = true;
  m_gs.ctm = m_gs.ctm_end = Transform();
  m_gs.active_start = m_gs.active_end = true;
  m_coordinate_systems["world"] = Transform();
  // pbrt's sensor scales every radiance by the imaging ratio (exposure time times ISO / 100).
  m_emission_scale = (m_camera.shutter_close - m_camera.shutter_open) * m_iso / 100.0f;
  if (m_emission_scale != 1.0f)
    m_diag.warn(d.loc, fmt::format("the exposure (shutter interval times ISO / 100) scales every light by {}", m_emission_scale));
}

void PbrtBuilder::world_end(Directive&) {}

void PbrtBuilder::color_space(Directive& d) {
  if (!rgb_color_space(d.strings[0]))
    pbrt_error(d.loc, fmt::format("ColorSpace \"{}\" is not known (expected \"srgb\", \"rec2020\", \"dci-p3\" or \"aces2065-1\")", d.strings[0]));
  m_gs.color_space = d.strings[0];
}

void PbrtBuilder::option(Directive& d) {
  const Param& p = d.params.params[0];
  if (p.name == "seed" && p.type == ParamType::kInteger && p.numbers.size() == 1) {
    m_scene.settings.seed = uint64_t(int64_t(p.numbers[0]));
    return;
  }
  m_diag.warn(p.loc, fmt::format("Option \"{}\" is not supported and was ignored", p.declaration()));
}

// ---- Object instancing

void PbrtBuilder::object_begin(Directive& d) {
  if (m_current_object) pbrt_error(d.loc, fmt::format("ObjectBegin \"{}\" inside the definition of \"{}\"", d.strings[0], *m_current_object));
  m_stack.push_back(m_gs);
  m_stack_kind.push_back('o');
  if (m_objects.count(d.strings[0])) m_diag.warn(d.loc, fmt::format("object \"{}\" is defined again; the new definition replaces it", d.strings[0]));
  m_objects[d.strings[0]] = std::make_shared<ObjectDefinition>(ObjectDefinition{d.strings[0], {}, {}, Transform()});
  m_current_object = d.strings[0];
}

void PbrtBuilder::object_end(Directive& d) {
  if (!m_current_object) {
    m_diag.warn(d.loc, "ObjectEnd without ObjectBegin was ignored");
    return;
  }
  while (!m_stack.empty() && m_stack_kind.back() != 'o') {
    m_diag.warn(d.loc, "an AttributeBegin inside the object definition is still open; ObjectEnd closes it");
    m_stack.pop_back();
    m_stack_kind.pop_back();
  }
  if (!m_stack.empty()) {
    m_gs = std::move(m_stack.back());
    m_stack.pop_back();
    m_stack_kind.pop_back();
  }
  m_current_object.reset();
}

void PbrtBuilder::object_instance(Directive& d) {
  if (m_current_object) pbrt_error(d.loc, "ObjectInstance is not allowed inside an object definition");
  auto it = m_objects.find(d.strings[0]);
  if (it == m_objects.end()) pbrt_error(d.loc, fmt::format("ObjectInstance: no object named \"{}\"", d.strings[0]));
  if (!same_matrix(m_gs.ctm, m_gs.ctm_end))
    m_diag.warn(d.loc, "motion blur is not supported; the instance stays at its start transform");
  // An instance's shapes are placed by the transform at ObjectInstance times their own.
  const std::shared_ptr<ObjectDefinition>& def = it->second;
  if (def->shapes.empty()) return;  // nothing to place
  if (def->uses.empty()) {
    m_used_objects.push_back(def);
    def->first_ctm = m_gs.ctm;
  }
  const Instance instance(0, m_gs.ctm);
  if (!instance.finite())
    pbrt_error(d.loc, fmt::format("ObjectInstance \"{}\": the transform or its inverse is beyond the range of 32-bit floats", it->first));
  count_primitives(1, d.loc);
  def->uses.emplace_back(instance, d.loc);
}

void PbrtBuilder::instantiate_objects() {
  for (const std::shared_ptr<ObjectDefinition>& def : m_used_objects) {
    if (def->uses.size() == 1) {
      // Placed once: its shapes go into the world as any others, where a second level of
      // acceleration would only cost time.
      m_primitives -= 1;
      build_recorded(*def, &def->first_ctm);
      continue;
    }
    const int64_t index = build_object(*def);
    if (index < 0) {
      m_diag.warn(def->uses[0].second, fmt::format("ObjectInstance \"{}\": the object has no shape that can be rendered", def->name));
      m_primitives -= def->uses.size();
      continue;
    }
    const Bounds3 box = m_scene.objects[size_t(index)].bounds();
    for (auto& [instance, loc] : def->uses) {
      instance.object = uint32_t(index);
      if (!within_coordinate_limit(instance.world_bounds(box)))
        pbrt_error(loc, fmt::format("ObjectInstance \"{}\": the instance reaches beyond the coordinate limit of 1e30", def->name));
      m_scene.instances.push_back(instance);
    }
  }
  m_used_objects.clear();
}

void PbrtBuilder::build_recorded(const ObjectDefinition& def, const Transform* placement) {
  for (const RecordedShape& r : def.shapes) {
    Directive copy = r.directive;
    auto at = r.state.attributes.find("shape");
    copy.params.defaults = at == r.state.attributes.end() ? nullptr : &at->second;
    build_shape(copy, r.state, placement ? *placement * r.state.ctm : r.state.ctm, true);
  }
}

int64_t PbrtBuilder::build_object(const ObjectDefinition& def) {
  // The shapes are built as the scene's own would be, by their own transform, into the
  // scene's arrays set aside for the time; their primitives count once against the scene's
  // limit, however many instances.
  Object object;
  object.name = def.name;
  std::swap(object.shapes, m_scene.shapes);
  std::swap(object.meshes, m_scene.meshes);
  std::map<std::pair<uint32_t, bool>, CurveBatch> world_curves;
  std::swap(world_curves, m_curves);
  build_recorded(def, nullptr);
  flush_curves();
  std::swap(world_curves, m_curves);
  std::swap(object.shapes, m_scene.shapes);
  std::swap(object.meshes, m_scene.meshes);
  if (object.shapes.empty() && object.meshes.empty()) return -1;
  m_scene.objects.push_back(std::move(object));
  return int64_t(m_scene.objects.size() - 1);
}

Scene PbrtBuilder::finish(const FileLoc& end) {
  if (!m_stack.empty())
    m_diag.warn(end, fmt::format("{} AttributeBegin without AttributeEnd at the end of the scene", m_stack.size()));
  if (m_current_object) m_diag.warn(end, fmt::format("the definition of object \"{}\" is not closed by ObjectEnd", *m_current_object));
  finish_camera();
  check_media_defined();
  m_scene.camera_medium = m_camera.medium;
  instantiate_objects();
  flush_curves();
  return std::move(m_scene);
}

}  // namespace tray
