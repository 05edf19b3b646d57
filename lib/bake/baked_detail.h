#pragma once
// Internal to lib/bake: what the writer and the reader share (attribute table, keyframe
// JSON, Draco mesh building/decoding). Not part of the stage's interface.

#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "bake/baked_asset.h"
#include "bake/write_baked.h"

namespace draco {
class Mesh;
}

namespace st::bake_detail {

// Thrown inside the reader's parsing code and turned into Code::kInvalidInput at its
// boundary (ReadBaked), with the file name in front.
struct FormatError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

enum class AttrKind { kPosition, kNormal, kGeneric };

// One per-vertex attribute as stored in a file.
struct AttributeRef {
  std::string name;
  AttrKind kind = AttrKind::kGeneric;
  int components = 1;
  const float* data = nullptr;  // vertex_count × components floats
  int bits = 0;                 // quantization bits, 0 = none
};

// Every attribute the asset has, in file order: POSITION, NORMAL, curvature attributes,
// then per keyframe shading offset and ridge threshold.
std::vector<AttributeRef> ListAttributes(const BakedAsset& a, const BakeWriteOptions& o);

// Components of a known attribute name (per-keyframe names with k < keyframes), or 0 when
// the name is not one of ours. Resizes the matching array of `a` to n entries and returns
// its storage in *out.
int AttributeStorage(BakedAsset& a, const std::string& name, std::size_t n, float** out);

std::string ShadingOffsetName(std::size_t k);
std::string RidgeThresholdName(std::size_t k);
const char* LineKindName(int kind);  // 0 strokes, 1 contours, 2 borders
const BakedPolylines& LineKind(const BakedKeyframe& f, int kind);
BakedPolylines& LineKind(BakedKeyframe& f, int kind);

// The keyframe record without lines (docs/format.md "Keyframe record").
nlohmann::ordered_json KeyframeJson(const BakedAsset& a, std::size_t k);
// Parses the scalar part of a keyframe record into f (throws FormatError).
void ParseKeyframeJson(const nlohmann::json& j, std::size_t k, BakedKeyframe& f);
// The keyframe's analysis record members (part of ParseKeyframeJson); `where` names the
// keyframe in messages.
void ParseAnalysisRecord(const nlohmann::json& j, const std::string& where, BakedKeyframe& f);
// Polyline offsets array of a line record (throws FormatError), checked against the point
// count.
std::vector<std::uint32_t> ParseOffsets(const nlohmann::json& j, std::size_t points,
                                        const std::string& what);

// JSON access that throws FormatError naming `what` instead of nlohmann's exceptions.
const nlohmann::json& Member(const nlohmann::json& obj, const char* key, const std::string& what);
const nlohmann::json* OptionalMember(const nlohmann::json& obj, const char* key);
std::uint64_t AsIndex(const nlohmann::json& j, const std::string& what);
double AsNumber(const nlohmann::json& j, const std::string& what);

// The Draco mesh of an asset (no unreferenced vertices; validated). Attribute names go into
// attribute metadata ("name"); when `geometry_metadata` is set, its entries are added too.
// unique_ids[i] is the Draco unique id of attrs[i].
struct DracoBuild {
  std::unique_ptr<draco::Mesh> mesh;
  std::vector<std::uint32_t> unique_ids;
  std::vector<int> attribute_ids;
};
DracoBuild BuildDracoMesh(const BakedAsset& a, const std::vector<AttributeRef>& attrs);
// Draco's prediction scheme for attribute `name` (a draco::PredictionSchemeMethod value;
// PREDICTION_UNDEFINED = Draco's choice for the speed), docs/format.md "Quantization and
// precision".
int DracoPrediction(const std::string& name, int draco_speed);
// Encodes with Edgebreaker, the bits in attrs and DracoPrediction's schemes (throws
// std::runtime_error on failure).
// `counts`, when given, receives the point and face counts a decoder will produce (Draco's
// own figures: a non-manifold vertex may become several points).
struct DracoCounts {
  std::size_t points = 0, faces = 0;
};
std::vector<std::uint8_t> EncodeDracoMesh(const DracoBuild& b,
                                          const std::vector<AttributeRef>& attrs,
                                          const BakeWriteOptions& o, DracoCounts* counts = nullptr);
// Per-component min and max of attrs[i] as a decoder will return it: the values quantized
// and dequantized by Draco's own transform with attrs[i].bits (the input when 0). Every
// decoded point carries one of the input values, so these are the decoded data's bounds
// without decoding (what glTF's POSITION min/max must hold).
void DecodedMinMax(const DracoBuild& b, const std::vector<AttributeRef>& attrs, std::size_t i,
                   float* lo, float* hi);
// Decodes a Draco mesh bitstream (throws FormatError).
std::unique_ptr<draco::Mesh> DecodeDracoMesh(const std::uint8_t* data, std::size_t size);
// Copies the decoded positions, triangles and the attribute with unique id `uid` into `a`
// under `name`; throws FormatError when the id is missing or its component count is wrong.
void CopyDracoGeometry(const draco::Mesh& m, BakedAsset& a);
void CopyDracoAttribute(const draco::Mesh& m, std::uint32_t uid, const std::string& name,
                        BakedAsset& a);

}  // namespace st::bake_detail
