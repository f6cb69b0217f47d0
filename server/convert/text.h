// Text at the API boundary. Every text field of the API is a protobuf
// `string`, which must hold valid UTF-8: a C++ client can still send other
// bytes (its library only logs them), and such a request does not even parse
// on the server; one stored name that is not UTF-8 would make every reply that
// carries it unreadable for every client. So text is checked where it enters
// (CheckText; UnreadableMessage and services/request_errors.h for a request
// that does not parse), and text read back from a store written before these
// checks is escaped wherever it goes into a reply (ShownText,
// EscapeTextFields).
#pragma once

#include <google/protobuf/message.h>

#include <string>
#include <string_view>

#include "skeletonlab/status.h"

namespace skeletonlab::server {

// INVALID_ARGUMENT (reason BAD_UTF8) "<what> is not valid UTF-8 (byte N is
// 0xNN)" when `text` is not valid UTF-8; `what` names the field for people
// ("the document name", "the comment text").
Status CheckText(std::string_view text, std::string_view what);

// Stored text as a reply may carry it: unchanged when valid UTF-8, otherwise
// every invalid byte written as `\xNN` (EscapeInvalidUtf8).
std::string ShownText(std::string_view stored);

// Escapes, as ShownText does, every string field of `message` and of the
// messages it holds (repeated fields and maps included) that is not valid
// UTF-8. For replies built from stored rows (documents, comments, meshes): a
// reflection walk, so for small messages, never a whole skeleton.
void EscapeTextFields(google::protobuf::Message* message);

// Parses a message read back from the store, whose string fields may hold
// bytes that are not UTF-8 (written before these checks, e.g. a comment
// imported from a file): where a strict parse fails, every string field is
// escaped as ShownText does, so that the document still opens. False only
// when the bytes are not such a message at all.
bool ParseStored(std::string_view blob, google::protobuf::Message* out);

// The path ("header.name", "shares[2].user") of the first string field of
// `message`, or of a message it holds, that is not valid UTF-8; empty when
// every one is.
std::string FindInvalidUtf8Field(const google::protobuf::Message& message);

// Why a message did not parse, from what the parser left in `partial` (it
// keeps the fields read up to the failure, the offending string included):
// INVALID_ARGUMENT, reason BAD_UTF8, naming the field ("the document name is
// not valid UTF-8 (byte 4 is 0xE9; ImportHeader.name)") when a string field
// holds bytes that are not UTF-8; else INVALID_ARGUMENT BAD_REQUEST ("... is
// not a valid ImportDocumentRequest"). `nothing` ends the message ("nothing
// was imported").
Status UnreadableMessage(const google::protobuf::Message& partial, std::string_view nothing);

}  // namespace skeletonlab::server
