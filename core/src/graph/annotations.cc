#include "skeletonlab/graph/annotations.h"

#include <algorithm>

#include "skeletonlab/text/utf8.h"

namespace skeletonlab {

Status ValidateTag(std::string_view tag) {
  auto bad = [&](const std::string& why) {
    return Status::InvalidArgument("tag '" + EscapeInvalidUtf8(tag.substr(0, kMaxTagBytes)) +
                                   "' " + why)
        .WithReason("BAD_TAG");
  };
  if (tag.empty()) return Status::InvalidArgument("a tag cannot be empty").WithReason("BAD_TAG");
  if (tag.size() > kMaxTagBytes)
    return bad("is longer than " + std::to_string(kMaxTagBytes) + " bytes");
  if (!IsValidUtf8(tag)) return bad("is not valid UTF-8");
  for (unsigned char c : tag)
    if (c < 0x20 || c == 0x7f) return bad("holds a control character");
  if (tag.front() == ' ' || tag.back() == ' ') return bad("starts or ends with a space");
  return Status::Ok();
}

TagSet::TagSet(std::initializer_list<std::string_view> tags) {
  for (std::string_view t : tags) insert(t);
}

TagSet::TagSet(std::vector<std::string> tags) {
  if (tags.empty()) return;
  std::sort(tags.begin(), tags.end());
  tags.erase(std::unique(tags.begin(), tags.end()), tags.end());
  tags_ = std::make_unique<std::vector<std::string>>(std::move(tags));
}

TagSet::TagSet(const TagSet& o) {
  if (!o.empty()) tags_ = std::make_unique<std::vector<std::string>>(*o.tags_);
}

TagSet& TagSet::operator=(const TagSet& o) {
  if (this == &o) return *this;
  if (o.empty())
    tags_.reset();
  else
    tags_ = std::make_unique<std::vector<std::string>>(*o.tags_);
  return *this;
}

bool TagSet::contains(std::string_view tag) const {
  if (empty()) return false;
  return std::binary_search(tags_->begin(), tags_->end(), tag, std::less<>());
}

bool TagSet::insert(std::string_view tag) {
  if (!tags_) tags_ = std::make_unique<std::vector<std::string>>();
  auto it = std::lower_bound(tags_->begin(), tags_->end(), tag, std::less<>());
  if (it != tags_->end() && *it == tag) return false;
  tags_->insert(it, std::string(tag));
  return true;
}

bool TagSet::erase(std::string_view tag) {
  if (empty()) return false;
  auto it = std::lower_bound(tags_->begin(), tags_->end(), tag, std::less<>());
  if (it == tags_->end() || *it != tag) return false;
  tags_->erase(it);
  if (tags_->empty()) tags_.reset();
  return true;
}

std::string TagSet::Join(std::string_view separator) const {
  std::string out;
  for (const std::string& t : items()) {
    if (!out.empty()) out += separator;
    out += t;
  }
  return out;
}

bool operator==(const TagSet& x, const TagSet& y) {
  if (x.empty() || y.empty()) return x.empty() == y.empty();
  return *x.tags_ == *y.tags_;
}

bool Protection::ProtectsType(std::uint32_t type) const {
  return std::binary_search(types.begin(), types.end(), type);
}

}  // namespace skeletonlab
