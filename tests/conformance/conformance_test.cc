// Conformance of the clients to the operation descriptor: a `Command` case
// that one of them lacks fails here, naming the operation and the client.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <string>

#include "client/desktop/tools/operations.h"
#include "commands.h"
#include "convert/formats.h"
#include "operations.h"
#include "skeletonlab/io/format.h"
#include "skeletonlab/v1/catalog.h"

namespace skeletonlab {
namespace {

namespace pb = ::google::protobuf;

TEST(ConformanceTest, EveryCommandCaseIsInTheDescriptor) {
  const pb::OneofDescriptor* op = v1::Command::descriptor()->FindOneofByName("op");
  ASSERT_EQ(static_cast<std::size_t>(op->field_count()), v1::Operations().size());
  std::set<std::string> names;
  for (const v1::Operation& o : v1::Operations()) {
    SCOPED_TRACE(o.field->name());
    EXPECT_FALSE(o.name().empty()) << "no (operation) option";
    EXPECT_NE(o.info.group(), v1::OPERATION_GROUP_UNSPECIFIED);
    EXPECT_FALSE(o.summary.empty()) << "no summary comment";
    EXPECT_FALSE(o.description.empty()) << "no message comment";
    EXPECT_TRUE(names.insert(o.name()).second) << "duplicate name " << o.name();
    for (int i = 0; i < o.message->field_count(); ++i) {
      const pb::FieldDescriptor* f = o.message->field(i);
      // A field without a comment has no help text, unless it is the second
      // of a pair (a, b) sharing one option.
      if (v1::ParamOf(f).cli_name().empty() || i == 0 ||
          v1::ParamOf(o.message->field(i - 1)).cli_name() != v1::ParamOf(f).cli_name()) {
        EXPECT_FALSE(v1::CommentOf(f).empty()) << f->full_name() << " has no comment";
      }
    }
  }
}

TEST(ConformanceTest, EveryOperationHasAServerBinding) {
  for (const v1::Operation& o : v1::Operations()) {
    SCOPED_TRACE(o.name());
    v1::Command c;
    o.Select(&c);
    EXPECT_EQ(server::OpName(c), o.name());
    auto copied = std::make_shared<std::optional<ops::Clipboard>>();
    StatusOr<server::BoundCommand> b = server::BindCommand(c, server::CommandEnv{}, copied);
    // Default parameters may be refused (no branch, no target); a missing
    // binding is INTERNAL.
    if (!b.ok()) {
      EXPECT_NE(b.status().code(), StatusCode::kInternal) << b.status().message();
    } else {
      EXPECT_EQ(b->op, o.name());
      EXPECT_TRUE(static_cast<bool>(b->run));
      EXPECT_EQ(b->long_running, o.info.long_running());
    }
  }
}

// The names a client must accept for a field: its option or keyword, or the
// options a rotation becomes.
std::set<std::string> CliNamesOf(const pb::FieldDescriptor* f) {
  if (f->message_type() == v1::Rotation::descriptor()) return {"axis", "angle", "quaternion"};
  std::string name = v1::ParamOf(f).cli_name();
  if (name.empty()) {
    name = f->name();
    for (char& ch : name)
      if (ch == '_') ch = '-';
  }
  std::set<std::string> out{name};
  if (!v1::ParamOf(f).negation().empty()) out.insert(v1::ParamOf(f).negation());
  if (!v1::ParamOf(f).alias().empty()) out.insert(v1::ParamOf(f).alias());
  return out;
}

TEST(ConformanceTest, EveryOperationHasACliEntryWithEveryField) {
  for (const v1::Operation& o : v1::Operations()) {
    SCOPED_TRACE(o.name());
    const cli::OpSpec* spec = cli::FindOperation(o.name());
    ASSERT_NE(spec, nullptr) << "the CLI has no entry";
    EXPECT_TRUE(spec->unsupported.empty())
        << "no option derived for " << spec->unsupported.front();
    std::map<std::string, const cli::OptionSpec*> options;
    std::vector<cli::OptionSpec> specs = cli::OptionSpecs(*spec);
    for (const cli::OptionSpec& s : specs) options[s.name] = &s;
    for (int i = 0; i < o.message->field_count(); ++i) {
      const pb::FieldDescriptor* f = o.message->field(i);
      for (const std::string& name : CliNamesOf(f)) {
        auto it = options.find(name);
        ASSERT_NE(it, options.end()) << "no --" << name << " for " << f->full_name();
        EXPECT_FALSE(it->second->help.empty()) << "--" << name << " has no help";
        if (f->enum_type() != nullptr) {
          for (const pb::EnumValueDescriptor* v : v1::NamedValues(f->enum_type())) {
            EXPECT_NE(it->second->value.find(v1::ValueName(v)), std::string::npos)
                << "--" << name << " does not name " << v->full_name();
          }
        }
        // A number with value names (Node.type) and a TypeSet list their
        // names in the help.
        const pb::EnumDescriptor* names = nullptr;
        if (!v1::ParamOf(f).value_names().empty()) {
          names = pb::DescriptorPool::generated_pool()->FindEnumTypeByName(
              v1::ParamOf(f).value_names());
          ASSERT_NE(names, nullptr) << f->full_name() << ": value_names \""
                                    << v1::ParamOf(f).value_names() << "\" names no enum";
        } else if (f->message_type() == v1::TypeSet::descriptor()) {
          names = v1::NodeType_descriptor();
        }
        if (names != nullptr) {
          for (int k = 0; k < names->value_count(); ++k)
            EXPECT_NE(it->second->help.find(v1::ValueName(names->value(k))), std::string::npos)
                << "--" << name << " does not name " << names->value(k)->full_name();
        }
      }
    }
    EXPECT_NE(cli::OperationHelp(*spec).find(o.summary), std::string::npos);
    EXPECT_NE(cli::OperationList().find(o.name()), std::string::npos);
  }
}

// The field types the node annotations brought: a number with value names,
// a string, and a TypeSet (unset, empty, or listed by number and name).
TEST(ConformanceTest, TheCliReadsValueNamesStringsAndTypeSets) {
  auto build = [](const std::string& op, std::vector<std::pair<std::string, std::string>> opts) {
    cli::ParsedArgs a;
    for (const auto& [name, value] : opts) a.Add(name, value);
    const cli::OpSpec* spec = cli::FindOperation(op);
    EXPECT_NE(spec, nullptr) << op;
    return spec ? cli::BuildCommand(*spec, a) : v1::Command();
  };
  EXPECT_EQ(build("set-type", {{"nodes", "1"}, {"type", "soma"}}).set_type().type(), 1u);
  EXPECT_EQ(build("set-type", {{"nodes", "1"}, {"type", "Basal_Dendrite"}}).set_type().type(), 3u);
  EXPECT_EQ(build("set-type", {{"nodes", "1"}, {"type", "undefined"}}).set_type().type(), 0u);
  EXPECT_EQ(build("set-type", {{"nodes", "1"}, {"type", "42"}}).set_type().type(), 42u);
  EXPECT_THROW(build("set-type", {{"nodes", "1"}, {"type", "tentacle"}}), cli::UsageError);
  EXPECT_EQ(build("tag", {{"nodes", "1"}, {"tag", "check me"}}).tag().tag(), "check me");
  EXPECT_THROW(build("tag", {{"nodes", "1"}}), cli::UsageError);  // required
  EXPECT_FALSE(build("smooth", {{"all", "true"}}).smooth().has_protect_types());
  v1::Command none = build("smooth", {{"all", "true"}, {"protect-types", "none"}});
  EXPECT_TRUE(none.smooth().has_protect_types());
  EXPECT_EQ(none.smooth().protect_types().types_size(), 0);
  v1::Command some = build("prune", {{"branch", "1-2"}, {"protect-types", "soma, 2,end-point,9"}});
  EXPECT_EQ(std::vector<std::uint32_t>(some.prune().protect_types().types().begin(),
                                       some.prune().protect_types().types().end()),
            (std::vector<std::uint32_t>{1, 2, 6, 9}));
  EXPECT_THROW(build("prune", {{"branch", "1-2"}, {"protect-types", "1,,2"}}), cli::UsageError);
  v1::Command recipe = cli::BuildCommandFromJson(
      nlohmann::json{{"op", "resample"}, {"all", true}, {"count", 4}, {"protect_types", nlohmann::json::array({"soma", 4})}},
      "operation 1");
  EXPECT_EQ(recipe.resample().protect_types().types_size(), 2);
  recipe = cli::BuildCommandFromJson(
      nlohmann::json{{"op", "smooth"}, {"protect-types", nlohmann::json::array()}}, "operation 1");
  EXPECT_TRUE(recipe.smooth().has_protect_types());
  EXPECT_EQ(recipe.smooth().protect_types().types_size(), 0);
}

TEST(ConformanceTest, EveryOperationHasADesktopAction) {
  for (const v1::Operation& o : v1::Operations()) {
    SCOPED_TRACE(o.name());
    EXPECT_NE(desktop::FindAction(o.name().c_str()), nullptr) << "the desktop has no action";
  }
}

std::string Capture(const std::string& command) {
  std::string out;
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(command.c_str(), "r"), pclose);
  if (!pipe) return out;
  std::array<char, 4096> buf;
  while (std::size_t n = std::fread(buf.data(), 1, buf.size(), pipe.get())) out.append(buf.data(), n);
  return out;
}

TEST(ConformanceTest, EveryOperationHasAPythonMethodWithEveryField) {
  // One line per operation method of skeletonlab.Document: "name p1 p2 ...".
  std::string listing = Capture(
      "PYTHONPATH='" SKELETONLAB_PYTHON_DIR "' PYTHONDONTWRITEBYTECODE=1 /usr/bin/python3 -c '"
      "import inspect, skeletonlab\n"
      "for n in dir(skeletonlab.Document):\n"
      "    f = getattr(skeletonlab.Document, n)\n"
      "    if n.startswith(\"_\") or not callable(f): continue\n"
      "    try: ps = inspect.signature(f).parameters\n"
      "    except (TypeError, ValueError): continue\n"
      "    print(n, *ps)\n' 2>&1");
  std::map<std::string, std::set<std::string>> methods;
  std::istringstream in(listing);
  for (std::string line; std::getline(in, line);) {
    std::istringstream words(line);
    std::string name, p;
    words >> name;
    while (words >> p) methods[name].insert(p);
  }
  ASSERT_FALSE(methods.empty()) << "the Python package did not load:\n" << listing;
  for (const v1::Operation& o : v1::Operations()) {
    SCOPED_TRACE(o.name());
    auto m = methods.find(o.field->name());
    ASSERT_NE(m, methods.end()) << "Python's Document has no method " << o.field->name();
    for (int i = 0; i < o.message->field_count(); ++i) {
      const pb::FieldDescriptor* f = o.message->field(i);
      EXPECT_TRUE(m->second.count(f->name()))
          << o.field->name() << "() has no parameter " << f->name();
    }
  }
}

TEST(ConformanceTest, EveryFormatHasANameExtensionsAndACoreFormat) {
  for (v1::SkeletonFormat f : v1::Formats()) {
    SCOPED_TRACE(v1::SkeletonFormat_Name(f));
    std::string name = v1::FormatName(f);
    EXPECT_NE(name, "unknown");
    EXPECT_EQ(v1::FormatByName(name), f);
    StatusOr<SkeletonFormat> core = server::FormatFromProto(f);
    ASSERT_TRUE(core.ok()) << core.status().message();
    EXPECT_EQ(FormatName(*core), name);
    EXPECT_EQ(server::FormatToProto(*core), f);
    EXPECT_EQ(v1::FormatFromPath("a/b/c." + name), f) << "the file ending ." << name;
  }
  EXPECT_EQ(v1::FormatFromPath("X.POLYLINES.TXT"), v1::POLYLINES);
  EXPECT_EQ(v1::FormatFromPath("x.txt"), v1::SKELETON_FORMAT_UNSPECIFIED);
}

TEST(ConformanceTest, EnumNamesComeFromTheDescriptor) {
  EXPECT_EQ(v1::ValueName(v1::MergeOp::Position_descriptor()->FindValueByNumber(v1::MergeOp::KEEP_A)),
            "keep-a");
  std::vector<const pb::EnumValueDescriptor*> modes =
      v1::NamedValues(v1::SetRadiusOp::Mode_descriptor());
  ASSERT_EQ(modes.size(), 3u);
  EXPECT_EQ(v1::ValueName(modes[0]), "set");
}

}  // namespace
}  // namespace skeletonlab
