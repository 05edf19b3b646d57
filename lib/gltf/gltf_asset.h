#pragma once
// The glTF stage's manual, part 1: a glTF 2.0 asset as read (issue 21; docs/gltf.md).
//
// A GltfAsset keeps two views of one document:
// - `json`: the document exactly as written (key order kept), the source of the enriched
//   output (write_enriched_gltf.h), so nothing a parser does not model is lost: unknown
//   properties and extensions, extras, names;
// - the typed model parsed by tinygltf (tiny_gltf_ns.h), with every buffer's bytes loaded
//   (GLB BIN chunk, data URIs, external files) and every image's bytes as stored (never
//   decoded), and our decoded view of the meshes: per primitive its attributes as float
//   arrays in the primitive's own vertex order (for KHR_draco_mesh_compression primitives:
//   the decoder's order), triangulated.
//
// Scene: the default scene (`scene`, else scenes[0], else every root node), walked depth
// first from its root nodes in order; every node with a mesh is an instance with its world
// matrix (node matrix, or T·R·S, times the parents'). Skins, animations and morph targets are
// not applied here (the rest shape is the scene as authored); they are read into lib/anim's
// records (`animations`, `skins`, `nodes`, each primitive's `influences` and `morph`) so
// that pose_gltf_scene.h can pose the scene at an animation time (issue 22).
//
// Units are those of the file (glTF: metres), +Y up, counter-clockwise front faces; a world
// matrix with negative determinant flips the winding (glTF 2.0 §3.7.4), which the scene mesh
// undoes so triangles stay counter-clockwise seen from outside.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "anim/animation.h"
#include "mesh/mesh.h"

namespace st_tinygltf {
struct Model;
}

namespace st {

// glTF primitive modes (glTF 2.0 §3.7.2.1).
enum class GltfMode : int {
  kPoints = 0,
  kLines = 1,
  kLineLoop = 2,
  kLineStrip = 3,
  kTriangles = 4,
  kTriangleStrip = 5,
  kTriangleFan = 6
};

// One vertex attribute decoded to float: normalized integers mapped to [0, 1] / [-1, 1]
// as the specification says, other integers converted as they are (KHR_mesh_quantization
// positions keep their integer units; the node transform scales them).
struct GltfAttribute {
  int components = 0;
  int accessor = -1;  // the accessor it came from (-1: decoded from Draco)
  std::vector<float> values;  // vertex_count × components
};

struct GltfPrimitive {
  int mesh = -1;
  int index = -1;  // in meshes[mesh].primitives
  GltfMode mode = GltfMode::kTriangles;
  int material = -1;
  bool draco = false;     // stored with KHR_draco_mesh_compression
  bool analysed = false;  // triangles, strips or fans with POSITION: part of the analysed object
  std::size_t vertex_count = 0;
  std::map<std::string, GltfAttribute> attributes;  // every attribute, by glTF name
  std::vector<Tri> triangles;  // in this primitive's vertex numbering (strips/fans triangulated)
  std::vector<std::map<std::string, int>> targets;  // morph targets: attribute -> accessor
  // Issue 22 (read_gltf_animation.h): JOINTS_n/WEIGHTS_n (per_vertex 0: not skinned) and
  // the morph targets' POSITION/NORMAL deltas, in this primitive's vertex order.
  anim::SkinInfluences influences;
  anim::MorphTargets morph;
};

// A mesh placed in the default scene by a node.
struct GltfInstance {
  int node = -1;
  int mesh = -1;
  Eigen::Matrix4d world = Eigen::Matrix4d::Identity();
};

struct GltfAsset {
  std::string name;  // for messages (usually the path)
  bool binary = false;  // read from a .glb
  nlohmann::ordered_json json;
  std::shared_ptr<const st_tinygltf::Model> model;
  std::vector<std::vector<std::uint8_t>> buffers;  // bytes of buffers[i]
  std::vector<std::vector<std::uint8_t>> images;   // stored bytes of images[i] (PNG, JPEG...)
  std::vector<std::string> image_mime;             // images[i]'s MIME type (given or sniffed)
  // Files outside the document that it references (external buffers and images), as
  // resolved against the document's folder, in the order they were read.
  std::vector<std::filesystem::path> referenced_files;
  int scene = -1;  // the default scene (-1: none; every root node is used)
  // Every node as lib/anim's plain record (TRS or matrix, children, mesh, skin, morph
  // weights) and its parent (-1: root), for posing (issue 22: anim::PoseNodes with an
  // animation); the instances' world matrices are anim::PoseNodes' rest pose.
  std::vector<anim::Node> nodes;
  std::vector<int> parents;
  std::vector<GltfInstance> instances;            // mesh instances of the default scene
  std::vector<std::vector<GltfPrimitive>> meshes;  // [mesh][primitive]
  // Issue 22 (read_gltf_animation.h): animations, skins and each mesh's default morph
  // weights as lib/anim records; notes for the user (e.g. skin weights normalised).
  std::vector<anim::Animation> animations;
  std::vector<anim::Skin> skins;
  std::vector<std::vector<double>> mesh_weights;
  std::vector<std::string> notes;
};

}  // namespace st
