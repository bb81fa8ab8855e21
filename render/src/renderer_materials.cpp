// The renderer's materials and textures: a mesh's OBJ materials (per-face texture or colour, drawn as ranges
// of corners grouped by material) and the single texture of a textured mesh without materials.

#include "renderer_internals.h"

#include "spin/io/image.h"

#include <algorithm>
#include <cstdio>
#include <map>
#include <stb_image.h>
#include <string>
#include <tuple>
#include <vector>

namespace spin::render {

namespace {
// Reads an image into a new mipmapped texture; 0 and a reason when it cannot be read.
GLuint loadTexture(const std::string& path, std::string& reason) {
  std::FILE* file = nullptr;
  if (const Status s = openImageFile(path, kMaxTexturePixels, file); !s.ok()) { // before decoding anything
    reason = s.message;
    return 0;
  }
  int w = 0, h = 0, channels = 0;
  stbi_set_flip_vertically_on_load(1); // OpenGL's v = 0 is the image's bottom row
  stbi_uc* pixels = stbi_load_from_file(file, &w, &h, &channels, 4);
  stbi_set_flip_vertically_on_load(0);
  std::fclose(file);
  if (!pixels) {
    reason = stbi_failure_reason() ? stbi_failure_reason() : "unreadable";
    return 0;
  }
  GLuint t = 0;
  glGenTextures(1, &t);
  glBindTexture(GL_TEXTURE_2D, t);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, w, h, 0, GL_RGBA, GL_UNSIGNED_BYTE, pixels);
  glGenerateMipmap(GL_TEXTURE_2D);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  stbi_image_free(pixels);
  return t;
}
} // namespace

std::vector<MaterialDraw> materialsOf(const ObjModel& model) {
  std::vector<MaterialDraw> out(model.materialNames.size());
  for (size_t i = 0; i < out.size(); ++i) {
    if (i < model.diffuseTextures.size()) out[i].texturePath = model.diffuseTextures[i];
    if (i < model.diffuseColors.size() && model.diffuseColors[i].maxCoeff() > 0) {
      out[i].hasColor = true;
      for (int k = 0; k < 3; ++k) out[i].color[k] = static_cast<float>(model.diffuseColors[i][k]);
    }
  }
  return out;
}

std::vector<int> faceMaterialsOf(const ObjModel& model, const TriMesh& mesh) {
  std::vector<int> out(mesh.nFaces(), -1);
  for (int f = 0; f < mesh.nFaces(); ++f) {
    const int p = f < static_cast<int>(mesh.faceToPolygon.size()) ? mesh.faceToPolygon[f] : -1;
    if (p >= 0 && p < static_cast<int>(model.polyMaterial.size())) out[f] = model.polyMaterial[p];
  }
  return out;
}

void Geometry::setRanges(const std::vector<int>& slot, const std::vector<Range>& templates) {
  const int nSlots = static_cast<int>(templates.size()), nF = static_cast<int>(F.rows());
  std::vector<int> count(nSlots, 0);
  for (int k : slot) ++count[k];
  std::vector<int> start(nSlots + 1, 0);
  for (int k = 0; k < nSlots; ++k) start[k + 1] = start[k] + count[k];
  std::vector<GLuint> index(static_cast<size_t>(nCorners));
  std::vector<int> at(start.begin(), start.end() - 1);
  for (int f = 0; f < nF; ++f) {
    for (int c = 0; c < 3; ++c) index[3 * static_cast<size_t>(at[slot[f]]) + c] = static_cast<GLuint>(3 * f + c);
    ++at[slot[f]];
  }
  glBindVertexArray(vao[0]); // the index buffer is bound in every surface's vertex array (allocate)
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, indexBuffer);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, index.size() * sizeof(GLuint), index.data(), GL_STATIC_DRAW);
  glBindVertexArray(0);
  ranges.clear();
  for (int k = 0; k < nSlots; ++k) {
    if (count[k] == 0) continue;
    Range r = templates[k];
    r.first = 3 * start[k], r.count = 3 * count[k];
    ranges.push_back(r);
  }
}

std::vector<std::string> Renderer::setMaterials(const std::vector<MaterialDraw>& materials,
                                                const std::vector<int>& faceMaterial) {
  Internals& d = *d_;
  std::vector<std::string> warnings;
  d.clearMaterials();
  d.hasTexture = false;
  const int nF = static_cast<int>(d.full.F.rows());
  if (static_cast<int>(faceMaterial.size()) != nF) return {"the material list does not match the mesh"};
  const int nM = static_cast<int>(materials.size());
  // Materials that look the same share a slot (a range drawn at once): slot 0 is "no material" (-1), then one per
  // distinct texture and colour. Each texture file is read and uploaded once, however many materials name it,
  // and a file that cannot be read is said once.
  std::vector<char> used(nM, 0);
  for (int f = 0; f < nF; ++f)
    if (faceMaterial[f] >= 0 && faceMaterial[f] < nM) used[faceMaterial[f]] = 1;
  std::map<std::string, GLuint> textures; // by path; 0 for one that could not be read
  std::map<std::tuple<GLuint, bool, float, float, float>, int> slotOf;
  std::vector<int> materialSlot(nM, 0);
  d.slotTemplates.assign(1, Geometry::Range());
  for (int k = 0; k < nM; ++k) {
    if (!used[k]) continue; // a material no face uses: its texture is not read
    const MaterialDraw& m = materials[k];
    Geometry::Range r;
    if (!m.texturePath.empty()) {
      const auto [it, isNew] = textures.try_emplace(m.texturePath, 0);
      if (isNew) {
        std::string reason;
        it->second = loadTexture(m.texturePath, reason);
        if (it->second)
          d.materialTextures.push_back(it->second);
        else
          warnings.push_back(m.texturePath + ": cannot read texture (" + reason + "): its faces show the checker");
      }
      r.texture = it->second;
    }
    r.hasColor = m.hasColor;
    std::copy(m.color, m.color + 3, r.color);
    const auto look = std::make_tuple(r.texture, r.hasColor, r.color[0], r.color[1], r.color[2]);
    const auto [slot, isNewLook] = slotOf.try_emplace(look, static_cast<int>(d.slotTemplates.size()));
    if (isNewLook) d.slotTemplates.push_back(r);
    materialSlot[k] = slot->second;
  }
  d.faceSlot.resize(nF);
  for (int f = 0; f < nF; ++f)
    d.faceSlot[f] = faceMaterial[f] >= 0 && faceMaterial[f] < nM ? materialSlot[faceMaterial[f]] : 0;
  d.full.setRanges(d.faceSlot, d.slotTemplates);
  d.standInRanges();
  return warnings;
}

Status Renderer::setTexture(const std::string& path) {
  std::string reason;
  const GLuint t = loadTexture(path, reason); // the same reading and upload as a material's texture
  if (!t) return Status::invalid(path + ": cannot read texture (" + reason + ")"); // the previous one stays
  d_->clearMaterials();
  if (d_->texture) glDeleteTextures(1, &d_->texture);
  d_->texture = t;
  d_->hasTexture = true;
  return Status::success();
}

void Renderer::clearTexture() {
  d_->hasTexture = false;
  d_->clearMaterials();
}
int Renderer::materialTextureCount() const {
  return static_cast<int>(d_->materialTextures.size());
}

int Renderer::materialRangeCount() const {
  return static_cast<int>(d_->full.ranges.size());
}

bool Renderer::hasTexture() const {
  return d_->hasTexture || !d_->materialTextures.empty();
}

} // namespace spin::render
