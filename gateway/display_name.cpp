#include "gateway/display_name.h"

#include <unicode/normalizer2.h>
#include <unicode/uchar.h>
#include <unicode/unistr.h>
#include <unicode/uspoof.h>

#include <memory>

#include "gateway/validation.h"

namespace bionic::gateway {
namespace {

struct SpoofCloser {
  void operator()(USpoofChecker* c) const { uspoof_close(c); }
};

// One checker per thread: ICU's checkers may be used by one thread at a time.
USpoofChecker* Checker() {
  thread_local std::unique_ptr<USpoofChecker, SpoofCloser> checker = [] {
    UErrorCode error = U_ZERO_ERROR;
    std::unique_ptr<USpoofChecker, SpoofCloser> c(uspoof_open(&error));
    uspoof_setChecks(c.get(), USPOOF_RESTRICTION_LEVEL | USPOOF_INVISIBLE | USPOOF_MIXED_NUMBERS,
                     &error);
    uspoof_setRestrictionLevel(c.get(), USPOOF_MODERATELY_RESTRICTIVE);
    return c;
  }();
  return checker.get();
}

}  // namespace

StatusOr<std::string> NormalizeDisplayName(const std::string& raw, const std::string& field,
                                           size_t max_characters) {
  BIONIC_RETURN_IF_ERROR(CheckText(raw, field, max_characters));
  UErrorCode error = U_ZERO_ERROR;
  const icu::Normalizer2* nfc = icu::Normalizer2::getNFCInstance(error);
  if (U_FAILURE(error)) return Status::Internal("ICU has no NFC normalizer");
  icu::UnicodeString name = nfc->normalize(icu::UnicodeString::fromUTF8(raw), error);
  if (U_FAILURE(error)) return Status::InvalidArgument(field + " must be UTF-8 text");
  int32_t begin = 0, end = name.length();
  while (begin < end && u_isUWhiteSpace(name.char32At(begin))) begin = name.moveIndex32(begin, 1);
  while (end > begin && u_isUWhiteSpace(name.char32At(name.moveIndex32(end, -1)))) {
    end = name.moveIndex32(end, -1);
  }
  if (begin == end) return Status::InvalidArgument(field + " must not be blank");
  std::string out;
  name.tempSubStringBetween(begin, end).toUTF8String(out);
  error = U_ZERO_ERROR;
  const int32_t failed = uspoof_checkUTF8(Checker(), out.c_str(), -1, nullptr, &error);
  if (U_FAILURE(error) || failed != 0) {
    return Status::InvalidArgument(
        field +
        " mixes letters of scripts that look alike (such as a Cyrillic А among Latin "
        "letters); type it in one script");
  }
  return out;
}

std::string NameKey(const std::string& normalized) {
  icu::UnicodeString folded = icu::UnicodeString::fromUTF8(normalized).foldCase();
  std::string utf8;
  folded.toUTF8String(utf8);
  UErrorCode error = U_ZERO_ERROR;
  std::string skeleton(utf8.size() * 4 + 16, '\0');
  const int32_t length = uspoof_getSkeletonUTF8(Checker(), 0, utf8.c_str(), -1, skeleton.data(),
                                                static_cast<int32_t>(skeleton.size()), &error);
  if (U_FAILURE(error)) return utf8;
  skeleton.resize(static_cast<size_t>(length));
  return skeleton;
}

}  // namespace bionic::gateway
