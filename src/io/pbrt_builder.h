// The meaning of pbrt-v4 directives: the graphics state (transforms, attributes, the current
// material and area light), named materials, textures and objects, and the tray Scene that the
// shapes, lights, materials, camera and settings become. docs/pbrt-import.md lists what each
// directive and parameter becomes.
//
// Transforms follow pbrt exactly: every transform directive post-multiplies the current
// transform (CTM); the camera is placed by the inverse of the CTM at Camera; WorldBegin resets
// it. pbrt's camera space (+x right, +y up, +z forward, left-handed in pbrt's words) is tray's
// camera space as a map to the image, so camera_to_world is the inverse CTM unchanged, mirror
// and all: a scene looks as it does in pbrt, and `Scale -1 1 1` before LookAt flips the image
// as it does in pbrt.
#pragma once
#include <array>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "io/image_io.h"
#include "io/pbrt_parser.h"
#include "scene/scene.h"

namespace tray {

// A material as the shapes that follow refer to it: an index into Scene::materials (-1 for
// pbrt's default, diffuse 0.5, made when first needed), or pbrt's "interface" (no surface).
struct PbrtMaterialRef {
  int index = -1;
  bool interface = false;
  int32_t interior_medium = -1;  // the medium inside the shapes of a subsurface material
};

// The emission that AreaLightSource gives the shapes after it.
struct PbrtAreaLight {
  Rgb L{1.0f};          // radiance before `power` normalisation
  float power = -1;     // > 0: total power each shape emits (pbrt's normalisation)
  bool two_sided = false;
  int32_t texture = -1;  // the scene texture of its "filename" image, which multiplies L
  Rgb texture_mean{1.0f}, texture_max{1.0f};
  FileLoc loc;
};

// Attribute "shape" | "light" | "material" | "medium" | "texture" defaults, shared by the copies
// of the graphics state (AttributeBegin, recorded object shapes): a copy costs a pointer however
// much the attributes hold, and a change copies them first if they are shared.
class PbrtAttributes {
 public:
  using Map = std::map<std::string, std::vector<Param>>;
  Map::const_iterator find(const std::string& target) const { return map().find(target); }
  Map::const_iterator end() const { return map().end(); }
  std::vector<Param>& edit(const std::string& target) {
    if (!m_map || m_map.use_count() > 1) m_map = std::make_shared<Map>(m_map ? *m_map : Map{});
    return (*m_map)[target];
  }

 private:
  const Map& map() const {
    static const Map kEmpty;
    return m_map ? *m_map : kEmpty;
  }
  std::shared_ptr<Map> m_map;
};

struct PbrtGraphicsState {
  Transform ctm, ctm_end;  // object to world at the start and end of the shutter interval
  bool active_start = true, active_end = true;
  bool reverse_orientation = false;
  PbrtMaterialRef material;
  std::optional<PbrtAreaLight> area_light;
  std::string color_space = "srgb";
  PbrtAttributes attributes;
  int32_t inside_medium = -1, outside_medium = -1;  // MediumInterface's, as scene media (-1: vacuum)
};

class PbrtBuilder : public PbrtTarget {
 public:
  // `main_folder` is the folder of the main scene file, where pbrt looks for files.
  PbrtBuilder(std::string main_folder, PbrtDiagnostics& diag);

  void directive(Directive& d) override;
  void begin_import(const FileLoc& loc) override;
  void end_import(const FileLoc& loc) override;

  // Completes the scene after the last directive (camera, settings) and returns it; `end`
  // names the main file for what is still open at its end.
  Scene finish(const FileLoc& end);

 private:
  using Handler = void (PbrtBuilder::*)(Directive&);
  struct Entry {
    std::string_view name;
    Handler handler;
    bool world;  // true: only after WorldBegin; false: only before it
    bool anywhere = false;
  };
  static const Entry kDirectives[];

  // Transforms and attributes (pbrt_builder.cpp).
  void transform_directive(Directive& d);
  void apply(const Transform& t, bool concat);
  void coordinate_system(Directive& d);
  void attribute_begin(Directive& d);
  void attribute_end(Directive& d);
  void attribute(Directive& d);
  void reverse_orientation(Directive& d);
  void world_begin(Directive& d);
  void world_end(Directive& d);
  void color_space(Directive& d);
  void option(Directive& d);
  void object_begin(Directive& d);
  void object_end(Directive& d);
  void object_instance(Directive& d);

  // Rendering options (pbrt_options.cpp).
  void camera(Directive& d);
  void film(Directive& d);
  void sampler(Directive& d);
  void integrator(Directive& d);
  void pixel_filter(Directive& d);
  void accelerator(Directive& d);
  void finish_camera();

  // Materials and textures (pbrt_materials.cpp).
  void material(Directive& d);
  void make_named_material(Directive& d);
  void named_material(Directive& d);
  void texture(Directive& d);
  PbrtMaterialRef build_material(const std::string& type, const ParamList& params, const FileLoc& loc,
                                 const std::string& what);
  uint32_t material_index(PbrtMaterialRef& ref);
  // Spectrum values: a parameter's colour (rgb, blackbody, spectrum or a texture's constant).
  enum class SpectrumUse { kAlbedo, kUnbounded, kIlluminant };
  std::optional<Rgb> spectrum(const ParamList& params, std::string_view name, SpectrumUse use, const std::string& what);
  Rgb spectrum_or(const ParamList& params, std::string_view name, Rgb def, SpectrumUse use, const std::string& what);
  std::optional<float> float_value(const ParamList& params, std::string_view name, const std::string& what);
  Rgb spectrum_of(const Param& p, SpectrumUse use, const std::string& what);
  // The scene texture of a "texture" parameter that names an image or checkerboard texture
  // (which is then bound, not averaged), or nullopt.
  std::optional<uint32_t> scene_texture(const ParamList& params, const std::string& name);
  // A float parameter given by a float texture that tray evaluates per hit (an image or a
  // checkerboard): its scene texture and its average.
  struct FloatTexture {
    uint32_t texture;
    float average;
  };
  std::optional<FloatTexture> float_scene_texture(const ParamList& params, const std::string& name);
  // One warning for each textured parameter that was replaced by its average.
  void report_unbound_textures(const std::string& what);
  // A linear RGB image (pbrt's "encoding": sRGB, linear or "gamma g") for textures and lights.
  Image read_pbrt_image(const std::string& file, const FileLoc& loc, const std::string& encoding);

  // Lights (pbrt_lights.cpp).
  void light_source(Directive& d);
  void image_point_light(Directive& d, bool goniometric, float scale, const std::string& what);
  void area_light_source(Directive& d);

  // Shapes (pbrt_shapes.cpp).
  struct ShapeTarget {
    uint32_t material;
    const PbrtAreaLight* light;  // null: the shape does not emit
    MediumInterface media{};
  };
  void shape(Directive& d);
  void build_shape(Directive& d, const PbrtGraphicsState& gs, const Transform& ctm, bool in_instance);
  void add_geometry(const ShapeGeometry& g, float area, const ShapeTarget& t, const FileLoc& loc);
  // Counts shapes and triangles against the BVH's limit of 2^27, so that instances and repeated
  // meshes stop there rather than when the memory is gone.
  void count_primitives(size_t n, const FileLoc& loc);
  // A world-space mesh; power_area holds, per triangle, the area of the pbrt shape it belongs to
  // (for "power"), or is empty when every triangle is a shape of its own.
  void add_mesh(TriangleMesh m, std::vector<float> power_area, const ShapeTarget& t, const FileLoc& loc,
                const std::string& what);

  // Curves (tessellated): the curves of each material that do not emit gather in one mesh (one
  // of tubes, one of ribbons), added at the end, so that a head of hair is one mesh and not
  // thousands.
  void add_curve(Directive& d, const ShapeTarget& t, const Transform& ctm, bool reverse);
  struct CurveBatch {
    TriangleMesh mesh;
    FileLoc loc;  // of its first curve
  };
  std::map<std::pair<uint32_t, bool>, CurveBatch> m_curves;  // by material and ribbon
  void flush_curves();

  // The scene material `material` with pbrt's shape alpha (Material::set_alpha), made once.
  uint32_t cut_out_material(uint32_t material, float alpha, int32_t texture);
  std::map<std::tuple<uint32_t, float, int32_t>, uint32_t> m_cut_out_materials;
  std::map<std::string, int32_t> m_normal_maps;  // scene textures of normal map files, by path

  std::string resolve_path(const std::string& file, const FileLoc& loc) const;
  void check_block(const Directive& d, const Entry& e);

  std::string m_main_folder;
  PbrtDiagnostics& m_diag;
  Scene m_scene;
  PbrtGraphicsState m_gs;
  std::vector<PbrtGraphicsState> m_stack;
  std::vector<char> m_stack_kind;  // 'a' attribute, 't' transform, 'i' import, 'o' object
  std::map<std::string, Transform> m_coordinate_systems;
  std::map<std::string, PbrtMaterialRef> m_named_materials;
  // A named texture: its average, and the scene texture that represents it exactly (image,
  // checkerboard), if any.
  struct NamedTexture {
    Rgb average;
    int scene_texture = -1;
    bool constant = true;
    int height_texture = -1;  // of noise: the unclamped values, for displacement (else scene_texture)
  };
  std::map<std::string, NamedTexture> m_float_textures, m_spectrum_textures;
  // Textured parameters read as their averages and not (yet) bound to their texture.
  std::vector<std::pair<FileLoc, std::string>> m_unbound;
  bool m_in_world = false;
  bool m_world_seen = false;

  // Object instancing: each object's shapes, recorded with their state, and the transforms of
  // its instances. At the end, an object placed once is built in place as world shapes; one
  // placed more often becomes a scene Object, built once in its own space, and Instances.
  struct RecordedShape {
    Directive directive;
    PbrtGraphicsState state;
  };
  struct ObjectDefinition {
    std::string name;
    std::vector<RecordedShape> shapes;
    // Each ObjectInstance's placement (its object set once the object is built), and the
    // first one's transform in double precision, for an object placed once.
    std::vector<std::pair<Instance, FileLoc>> uses;
    Transform first_ctm;
  };
  // By name; a new definition of a name replaces the old one for the instances after it.
  std::map<std::string, std::shared_ptr<ObjectDefinition>> m_objects;
  std::vector<std::shared_ptr<ObjectDefinition>> m_used_objects;  // in the order of first use
  void instantiate_objects();
  // Builds the recorded shapes, in the object's own space, into a new scene Object; returns its
  // index, or -1 when no shape of it can be rendered.
  int64_t build_object(const ObjectDefinition& def);
  // Builds an object's recorded shapes by their own transforms, after `placement` when given.
  void build_recorded(const ObjectDefinition& def, const Transform* placement);
  std::optional<std::string> m_current_object;

  // Options gathered before WorldBegin.
  struct CameraOptions {
    std::string type = "perspective";
    Transform camera_to_world;
    float fov = 90, lens_radius = 0, focal_distance = 1e6f;
    SphericalMapping mapping = SphericalMapping::kEqualArea;
    std::optional<std::array<float, 4>> screen_window;
    float shutter_open = 0, shutter_close = 1;
    int32_t medium = -1;  // the outside medium where the camera was declared
    std::vector<LensInterface> lens;  // realistic: the lens file's surfaces, in metres
    double lens_focus = 10;           // realistic: "focusdistance", metres
    std::optional<Aperture> aperture;  // realistic: the stop's shape ("aperture"), none for a circle
    FileLoc loc;
  } m_camera;
  double m_film_diagonal = 35;  // Film "diagonal", millimetres
  float m_iso = 100;
  float m_emission_scale = 1;  // pbrt's imaging ratio: exposure time * ISO / 100
  uint32_t m_default_material = UINT32_MAX;
  uint32_t m_interface_material = UINT32_MAX;  // for shapes of the "interface" material that bound media

  // Media (pbrt_media.cpp). A name gets its scene medium when first mentioned, by
  // MediumInterface or MakeNamedMedium, so that a medium may be defined after its use as in
  // pbrt-v4; names still undefined at the end are errors at their first use.
  void make_named_medium(Directive& d);
  void homogeneous_medium(Directive& d, Medium& m, const std::string& what);
  void grid_medium(Directive& d, Medium& m, const std::string& what, bool rgb);
  void nanovdb_medium(Directive& d, Medium& m, const std::string& what);
  void cloud_medium(Directive& d, Medium& m, const std::string& what);
  void finish_grid_medium(Directive& d, Medium& m, std::shared_ptr<MediumGrid> mg, const std::string& what);
  static std::shared_ptr<const VoxelGrid> blackbody_grid(const VoxelGrid& temperature, float offset, float scale, const VoxelGrid* le_scale);
  void medium_interface(Directive& d);
  int32_t medium_slot(const std::string& name, const FileLoc& loc);
  void check_media_defined() const;
  std::map<std::string, int32_t> m_media;
  std::map<std::string, FileLoc> m_undefined_media;
  size_t m_primitives = 0;
  // The pixels of every image read, against this bound.
  static constexpr size_t kMaxImagePixels = size_t(1) << 30;
  size_t m_image_pixels = 0;
};

}  // namespace tray
