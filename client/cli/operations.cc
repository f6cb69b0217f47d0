#include "operations.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>
#include <set>

namespace skeletonlab::cli {
namespace {

namespace pb = ::google::protobuf;
using Cmd = v1::Command;
using FD = pb::FieldDescriptor;

constexpr double kPi = 3.14159265358979323846;

std::string Dashed(const std::string& name) { return "--" + name; }

std::string Kebab(std::string s) {
  std::replace(s.begin(), s.end(), '_', '-');
  return s;
}

// The option name of a field: its (param).cli_name, else its name in kebab case.
std::string OptionName(const FD* f) {
  const std::string& n = v1::ParamOf(f).cli_name();
  return n.empty() ? Kebab(f->name()) : n;
}

bool IsMessage(const FD* f, const pb::Descriptor* d) {
  return f->cpp_type() == FD::CPPTYPE_MESSAGE && f->message_type() == d;
}

std::string TrimmedLower(const std::string& s) {
  std::size_t a = s.find_first_not_of(" \t\r\n");
  if (a == std::string::npos) return "";
  std::size_t b = s.find_last_not_of(" \t\r\n");
  std::string out = s.substr(a, b - a + 1);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

// "none" (or nothing, as an empty recipe list gives) for an empty TypeSet.
bool IsNone(const std::string& s) {
  std::string t = TrimmedLower(s);
  return t.empty() || t == "none";
}

// Setters of one field of the operation's message, by reflection.
struct Field {
  const v1::Operation* op;
  const FD* f;
  pb::Message* Msg(Cmd* c) const { return op->Select(c); }
  const pb::Reflection* R(Cmd* c) const { return Msg(c)->GetReflection(); }
  pb::Message* Sub(Cmd* c) const { return R(c)->MutableMessage(Msg(c), f); }
  pb::Message* AddSub(Cmd* c) const { return R(c)->AddMessage(Msg(c), f); }
};

void SetVec3(pb::Message* m, const std::vector<double>& xyz) {
  auto* v = static_cast<v1::Vec3*>(m);
  v->set_x(xyz[0]);
  v->set_y(xyz[1]);
  v->set_z(xyz[2]);
}

void SetLink(pb::Message* m, std::pair<std::uint64_t, std::uint64_t> ab) {
  auto* l = static_cast<v1::Link*>(m);
  l->set_a(ab.first);
  l->set_b(ab.second);
}

OpOption Flag(std::string name, std::string help, std::function<void(Cmd*, bool)> set) {
  std::string what = Dashed(name);
  return {{name, "", std::move(help)},
          [set, what](Cmd* c, const std::string& v) { set(c, ParseBool(v, what)); }};
}

// --axis/--angle/--degrees or --quaternion for a Rotation field.
std::vector<OpOption> RotationOptions(Field fd) {
  auto get = [fd](Cmd* c) { return static_cast<v1::Rotation*>(fd.Sub(c)); };
  return {
      {{"axis", "X,Y,Z", "rotation axis (need not be unit length)"},
       [get](Cmd* c, const std::string& v) {
         SetVec3(get(c)->mutable_axis_angle()->mutable_axis(), ParseNumbers(v, 3, "--axis"));
       }},
      {{"angle", "RADIANS", "rotation angle about --axis, counter-clockwise"},
       [get](Cmd* c, const std::string& v) {
         get(c)->mutable_axis_angle()->set_angle(ParseDouble(v, "--angle"));
       }},
      {{"degrees", "DEG", "rotation angle in degrees (instead of --angle)"},
       [get](Cmd* c, const std::string& v) {
         get(c)->mutable_axis_angle()->set_angle(ParseDouble(v, "--degrees") * kPi / 180.0);
       }},
      {{"quaternion", "W,X,Y,Z", "rotation as a unit quaternion (instead of --axis)"},
       [get](Cmd* c, const std::string& v) {
         std::vector<double> q = ParseNumbers(v, 4, "--quaternion");
         v1::Quaternion* out = get(c)->mutable_quaternion();
         out->set_w(q[0]);
         out->set_x(q[1]);
         out->set_y(q[2]);
         out->set_z(q[3]);
       }},
  };
}

void ValidateRotation(const ParsedArgs& a, bool required) {
  bool axis = a.Has("axis"), angle = a.Has("angle") || a.Has("degrees"), quat = a.Has("quaternion");
  if (a.Has("angle") && a.Has("degrees")) throw UsageError("give --angle or --degrees, not both");
  if (quat && (axis || angle))
    throw UsageError("give a rotation as --axis with --angle (or --degrees), or as --quaternion");
  if (axis != angle) throw UsageError("--axis and --angle (or --degrees) go together");
  if (required && !axis && !quat)
    throw UsageError("needs a rotation: --axis X,Y,Z with --angle RADIANS, or --quaternion W,X,Y,Z");
}

void Exclusive(const ParsedArgs& a, const std::vector<std::string>& names) {
  std::string given;
  int n = 0;
  for (const std::string& name : names)
    if (a.Has(name)) given += (n++ ? " and --" : "--") + name;
  if (n > 1) throw UsageError(given + " exclude each other");
}

// How a field shows on the command line, for the generic checks.
struct Presence {
  std::vector<std::string> options;  // any of these given means the field is
  std::string wording;               // "--count N", "a rotation (...)"
};

// The options one field becomes (none for the second field of a pair).
std::vector<OpOption> OptionsOf(const v1::Operation* op, const FD* f,
                                const std::map<std::string, std::vector<const FD*>>& by_name,
                                std::vector<std::string>* unsupported) {
  Field fd{op, f};
  const v1::ParamInfo& info = v1::ParamOf(f);
  std::string name = OptionName(f);
  std::string what = Dashed(name);
  std::string help = v1::CommentOf(f);
  std::vector<OpOption> out;
  switch (f->cpp_type()) {
    case FD::CPPTYPE_BOOL:
      out.push_back(Flag(name, help, [fd](Cmd* c, bool v) { fd.R(c)->SetBool(fd.Msg(c), fd.f, v); }));
      if (!info.negation().empty())
        out.push_back(Flag(info.negation(), "the opposite of --" + name,
                           [fd](Cmd* c, bool v) { fd.R(c)->SetBool(fd.Msg(c), fd.f, !v); }));
      return out;
    case FD::CPPTYPE_UINT64: {
      if (f->is_repeated()) {
        out.push_back({{name, "IDS", help, /*repeatable=*/true},
                       [fd, what](Cmd* c, const std::string& v) {
                         for (std::uint64_t id : ParseIds(v, what))
                           fd.R(c)->AddUInt64(fd.Msg(c), fd.f, id);
                       }});
        return out;
      }
      const std::vector<const FD*>& same = by_name.at(name);
      if (same.size() == 2) {
        if (same[0] != f) return out;  // the pair's option is made once
        const FD* second = same[1];
        out.push_back({{name, "A,B", help}, [fd, second, what](Cmd* c, const std::string& v) {
                         std::vector<std::uint64_t> ids = ParseIds(v, what);
                         if (ids.size() != 2)
                           throw UsageError(what + ": needs exactly two node ids, such as 3,5");
                         fd.R(c)->SetUInt64(fd.Msg(c), fd.f, ids[0]);
                         fd.R(c)->SetUInt64(fd.Msg(c), second, ids[1]);
                       }});
        return out;
      }
      out.push_back({{name, "ID", help}, [fd, what](Cmd* c, const std::string& v) {
                       fd.R(c)->SetUInt64(fd.Msg(c), fd.f, ParseId(v, what));
                     }});
      return out;
    }
    case FD::CPPTYPE_UINT32:
      if (!info.value_names().empty()) {
        // A number whose values have names (Node.type): --type soma, --type 7.
        const pb::EnumDescriptor* e =
            pb::DescriptorPool::generated_pool()->FindEnumTypeByName(info.value_names());
        if (e == nullptr || f->is_repeated()) break;
        std::string placeholder = info.placeholder().empty() ? "N" : info.placeholder();
        out.push_back({{name, placeholder, help + "; names: " + NamedNumberList(e)},
                       [fd, what, e](Cmd* c, const std::string& v) {
                         fd.R(c)->SetUInt32(fd.Msg(c), fd.f, ParseNamedNumber(v, e, what));
                       }});
        return out;
      }
      out.push_back({{name, "N", help}, [fd, what](Cmd* c, const std::string& v) {
                       std::uint64_t n = ParseUint(v, what);
                       if (n > 0xffffffffu) throw UsageError(what + ": " + v + " is too large");
                       fd.R(c)->SetUInt32(fd.Msg(c), fd.f, static_cast<std::uint32_t>(n));
                     }});
      return out;
    case FD::CPPTYPE_DOUBLE: {
      std::string placeholder = info.placeholder();
      if (placeholder.empty())
        placeholder = std::string(1, static_cast<char>(std::toupper(static_cast<unsigned char>(name[0]))));
      out.push_back({{name, placeholder, help}, [fd, what](Cmd* c, const std::string& v) {
                       fd.R(c)->SetDouble(fd.Msg(c), fd.f, ParseDouble(v, what));
                     }});
      return out;
    }
    case FD::CPPTYPE_STRING: {
      if (f->is_repeated() || f->type() == FD::TYPE_BYTES) break;
      std::string placeholder = info.placeholder().empty() ? "TEXT" : info.placeholder();
      out.push_back({{name, placeholder, help}, [fd, what](Cmd* c, const std::string& v) {
                       if (v.empty()) throw UsageError(what + ": needs a value");
                       fd.R(c)->SetString(fd.Msg(c), fd.f, v);
                     }});
      return out;
    }
    case FD::CPPTYPE_ENUM: {
      std::vector<std::string> names;
      std::vector<int> numbers;
      for (const pb::EnumValueDescriptor* v : v1::NamedValues(f->enum_type())) {
        names.push_back(v1::ValueName(v));
        numbers.push_back(v->number());
      }
      std::string placeholder;
      for (const std::string& n : names) placeholder += (placeholder.empty() ? "" : "|") + n;
      out.push_back({{name, placeholder, help}, [fd, what, names, numbers](Cmd* c, const std::string& v) {
                       fd.R(c)->SetEnumValue(fd.Msg(c), fd.f, numbers[ParseChoice(v, names, what)]);
                     }});
      return out;
    }
    case FD::CPPTYPE_MESSAGE:
      if (IsMessage(f, v1::Vec3::descriptor()) && !f->is_repeated()) {
        out.push_back({{name, "X,Y,Z", help}, [fd, what](Cmd* c, const std::string& v) {
                         SetVec3(fd.Sub(c), ParseNumbers(v, 3, what));
                       }});
        return out;
      }
      if (IsMessage(f, v1::Rotation::descriptor()) && !f->is_repeated()) return RotationOptions(fd);
      if (IsMessage(f, v1::TypeSet::descriptor()) && !f->is_repeated()) {
        // --protect-types 1,axon (numbers or NodeType names) or none: the set
        // is given (and empty), which is not the same as leaving it out.
        const pb::EnumDescriptor* e = v1::NodeType_descriptor();
        out.push_back({{name, "LIST",
                        help + "; LIST: comma-separated numbers or names (" + NamedNumberList(e) +
                            "), or none"},
                       [fd, what, e](Cmd* c, const std::string& v) {
                         auto* set = static_cast<v1::TypeSet*>(fd.Sub(c));
                         set->clear_types();
                         if (IsNone(v)) return;
                         for (std::uint32_t t : ParseNamedNumbers(v, e, what)) set->add_types(t);
                       }});
        return out;
      }
      if (IsMessage(f, v1::Link::descriptor()) && !f->is_repeated()) {
        out.push_back({{name, "A-B", help}, [fd, what](Cmd* c, const std::string& v) {
                         SetLink(fd.Sub(c), ParseLink(v, what));
                       }});
        return out;
      }
      if (IsMessage(f, v1::Link::descriptor())) {
        auto add = [fd](const std::string& opt) {
          return [fd, opt](Cmd* c, const std::string& v) {
            for (auto ab : ParseLinks(v, opt)) SetLink(fd.AddSub(c), ab);
          };
        };
        if (!info.alias().empty()) {
          out.push_back({{info.alias(), "A-B[,C-D...]", help, true}, add(Dashed(info.alias()))});
          out.push_back({{name, "A-B[,C-D...]", "the same as --" + info.alias(), true}, add(what)});
        } else {
          out.push_back({{name, "A-B[,C-D...]", help, true}, add(what)});
        }
        return out;
      }
      break;
    default:
      break;
  }
  unsupported->push_back(f->full_name());
  return out;
}

Presence PresenceOf(const FD* f) {
  const v1::ParamInfo& info = v1::ParamOf(f);
  std::string name = OptionName(f);
  if (IsMessage(f, v1::Rotation::descriptor()))
    return {{"axis", "quaternion"}, "a rotation (--axis with --angle, or --quaternion)"};
  Presence p{{name}, "--" + name};
  if (!info.alias().empty()) {
    p.options.insert(p.options.begin(), info.alias());
    p.wording = "--" + info.alias() + " A-B";
  }
  return p;
}

bool Given(const ParsedArgs& a, const Presence& p) {
  return std::any_of(p.options.begin(), p.options.end(),
                     [&](const std::string& o) { return a.Has(o); });
}

std::string OneOfWording(const std::vector<Presence>& ps) {
  std::string out;
  for (std::size_t i = 0; i < ps.size(); ++i)
    out += (i == 0 ? "" : i + 1 == ps.size() ? " or " : ", ") + ps[i].wording;
  return out;
}

// The checks that follow from the descriptor: required fields, proto oneofs
// (exactly one member), needs_one_of groups, flags with their negation, and a
// branch list against `all`.
std::function<void(const ParsedArgs&)> GenericChecks(const v1::Operation* op) {
  std::vector<std::function<void(const ParsedArgs&)>> checks;
  const pb::Descriptor* m = op->message;
  const FD* branches = nullptr;
  const FD* all = nullptr;
  for (int i = 0; i < m->field_count(); ++i) {
    const FD* f = m->field(i);
    const v1::ParamInfo& info = v1::ParamOf(f);
    bool rotation = IsMessage(f, v1::Rotation::descriptor());
    if (rotation) {
      bool required = info.required();
      checks.push_back([required](const ParsedArgs& a) { ValidateRotation(a, required); });
    } else if (info.required()) {
      Presence p = PresenceOf(f);
      checks.push_back([p](const ParsedArgs& a) {
        if (!Given(a, p)) throw UsageError("needs " + p.wording);
      });
    }
    if (!info.negation().empty()) {
      std::vector<std::string> both{OptionName(f), info.negation()};
      checks.push_back([both](const ParsedArgs& a) { Exclusive(a, both); });
    }
    if (IsMessage(f, v1::Link::descriptor()) && f->is_repeated()) branches = f;
    if (f->name() == "all" && f->cpp_type() == FD::CPPTYPE_BOOL) all = f;
  }
  for (int i = 0; i < m->oneof_decl_count(); ++i) {
    const pb::OneofDescriptor* o = m->oneof_decl(i);
    if (o->is_synthetic()) continue;  // a proto3 `optional`
    std::vector<std::string> names;
    std::vector<Presence> ps;
    for (int j = 0; j < o->field_count(); ++j) {
      names.push_back(OptionName(o->field(j)));
      ps.push_back(PresenceOf(o->field(j)));
    }
    checks.push_back([names, ps](const ParsedArgs& a) {
      Exclusive(a, names);
      if (std::none_of(ps.begin(), ps.end(), [&](const Presence& p) { return Given(a, p); }))
        throw UsageError("needs " + OneOfWording(ps));
    });
  }
  for (const std::string& group : op->info.needs_one_of()) {
    std::vector<Presence> ps;
    std::size_t at = 0;
    while (at < group.size()) {
      std::size_t end = group.find(' ', at);
      if (end == std::string::npos) end = group.size();
      if (end > at)
        if (const FD* f = m->FindFieldByName(group.substr(at, end - at))) ps.push_back(PresenceOf(f));
      at = end + 1;
    }
    checks.push_back([ps](const ParsedArgs& a) {
      if (std::none_of(ps.begin(), ps.end(), [&](const Presence& p) { return Given(a, p); }))
        throw UsageError("needs " + OneOfWording(ps));
    });
  }
  if (branches && all) {
    Presence p = PresenceOf(branches);
    std::string message = "give --" + p.options.front() + " or --all, not both";
    checks.insert(checks.begin(), [p, message](const ParsedArgs& a) {
      if (Given(a, p) && a.Has("all")) throw UsageError(message);
    });
  }
  return [checks](const ParsedArgs& a) {
    for (const auto& check : checks) check(a);
  };
}

// Checks across fields the descriptor cannot say, by operation.
const std::map<std::string, std::function<void(const ParsedArgs&, Cmd*)>>& CrossFieldChecks() {
  static const std::map<std::string, std::function<void(const ParsedArgs&, Cmd*)>> kChecks = {
      {"remove",
       [](const ParsedArgs& a, Cmd* c) {
         v1::RemoveOp* m = c->mutable_remove();
         if (a.Has("policy") && m->policy() == v1::RemoveOp::TRANSFER && !a.Has("to"))
           throw UsageError("--policy transfer needs --to ID (the neighbour receiving the links)");
         if (a.Has("to") && a.Has("policy") && m->policy() != v1::RemoveOp::TRANSFER)
           throw UsageError("--to goes with --policy transfer");
         if (a.Has("to")) m->set_policy(v1::RemoveOp::TRANSFER);
       }},
  };
  return kChecks;
}

std::string GroupName(v1::OperationGroup g) {
  switch (g) {
    case v1::OPERATION_GROUP_NODE: return "node";
    case v1::OPERATION_GROUP_BRANCH: return "branch";
    default: return "mesh";
  }
}

OpSpec Derive(const v1::Operation& op) {
  OpSpec s;
  s.op = &op;
  s.name = op.name();
  s.summary = op.summary;
  s.group = GroupName(op.info.group());
  s.long_running = op.info.needs_mesh();
  const pb::Descriptor* m = op.message;
  std::map<std::string, std::vector<const FD*>> by_name;
  for (int i = 0; i < m->field_count(); ++i)
    if (m->field(i)->cpp_type() == FD::CPPTYPE_UINT64 && !m->field(i)->is_repeated())
      by_name[OptionName(m->field(i))].push_back(m->field(i));
  std::vector<const FD*> defaults_true;
  for (int i = 0; i < m->field_count(); ++i) {
    const FD* f = m->field(i);
    for (OpOption& o : OptionsOf(&op, f, by_name, &s.unsupported)) s.options.push_back(std::move(o));
    if (v1::ParamOf(f).default_true()) defaults_true.push_back(f);
  }
  auto generic = GenericChecks(&op);
  auto cross = CrossFieldChecks().find(op.name());
  std::function<void(const ParsedArgs&, Cmd*)> extra;
  if (cross != CrossFieldChecks().end()) extra = cross->second;
  s.validate = [generic, extra](const ParsedArgs& a, Cmd* c) {
    generic(a);
    if (extra) extra(a, c);
  };
  // Selecting the operation (also when no option is given) and its defaults.
  const v1::Operation* opp = &op;
  s.init = [opp, defaults_true](Cmd* c) {
    pb::Message* msg = opp->Select(c);
    for (const FD* f : defaults_true) msg->GetReflection()->SetBool(msg, f, true);
  };
  return s;
}

// `text` broken into lines of at most `width` columns.
std::string Wrap(const std::string& text, std::size_t width) {
  std::string out, line;
  std::size_t at = 0;
  while (at < text.size()) {
    std::size_t end = text.find(' ', at);
    if (end == std::string::npos) end = text.size();
    std::string word = text.substr(at, end - at);
    if (!line.empty() && line.size() + 1 + word.size() > width) {
      out += line + "\n";
      line.clear();
    }
    line += (line.empty() ? "" : " ") + word;
    at = end + 1;
  }
  return out + line;
}

// A recipe value as the option's text.
std::string JsonToText(const nlohmann::json& v, const std::string& what, bool flag) {
  if (flag) {
    if (!v.is_boolean()) throw UsageError(what + ": must be true or false");
    return v.get<bool>() ? "true" : "false";
  }
  if (v.is_string()) return v.get<std::string>();
  if (v.is_number()) return v.dump();
  if (v.is_boolean()) throw UsageError(what + ": must be a value, not true or false");
  if (v.is_array()) {
    std::string out;
    for (const nlohmann::json& item : v) {
      if (!out.empty()) out += ",";
      if (item.is_number()) {
        out += item.dump();
      } else if (item.is_string()) {  // a name in a list of node types
        out += item.get<std::string>();
      } else if (item.is_array() && item.size() == 2 && item[0].is_number() && item[1].is_number()) {
        out += item[0].dump() + "-" + item[1].dump();
      } else {
        throw UsageError(what + ": list items must be numbers, names or [a, b] pairs");
      }
    }
    return out;
  }
  throw UsageError(what + ": unsupported value " + v.dump());
}

}  // namespace

std::uint32_t ParseNamedNumber(const std::string& s, const pb::EnumDescriptor* names,
                               const std::string& what) {
  std::string t = TrimmedLower(s);
  if (!t.empty() && std::all_of(t.begin(), t.end(),
                                [](char c) { return std::isdigit(static_cast<unsigned char>(c)); })) {
    std::uint64_t n = ParseUint(t, what);
    if (n > 0xffffffffu) throw UsageError(what + ": " + s + " is too large");
    return static_cast<std::uint32_t>(n);
  }
  std::replace(t.begin(), t.end(), '_', '-');
  std::string list;
  for (int i = 0; i < names->value_count(); ++i) {
    const pb::EnumValueDescriptor* v = names->value(i);
    if (v1::ValueName(v) == t) return static_cast<std::uint32_t>(v->number());
    list += (list.empty() ? "" : ", ") + v1::ValueName(v);
  }
  throw UsageError(what + ": '" + s + "' is neither a number nor one of " + list);
}

std::vector<std::uint32_t> ParseNamedNumbers(const std::string& s, const pb::EnumDescriptor* names,
                                             const std::string& what) {
  std::vector<std::uint32_t> out;
  std::size_t at = 0;
  for (;;) {
    std::size_t end = s.find(',', at);
    std::string item = s.substr(at, end == std::string::npos ? std::string::npos : end - at);
    if (TrimmedLower(item).empty())
      throw UsageError(what + ": '" + s + "' has an empty item (give numbers or names, such as 1,axon)");
    out.push_back(ParseNamedNumber(item, names, what));
    if (end == std::string::npos) break;
    at = end + 1;
  }
  return out;
}

std::string NumberName(std::uint32_t n, const pb::EnumDescriptor* names) {
  if (n > 0x7fffffffu) return "";
  const pb::EnumValueDescriptor* v = names->FindValueByNumber(static_cast<int>(n));
  return v == nullptr ? "" : v1::ValueName(v);
}

std::string NamedNumberList(const pb::EnumDescriptor* names) {
  std::string out;
  for (int i = 0; i < names->value_count(); ++i)
    out += (out.empty() ? "" : ", ") + std::to_string(names->value(i)->number()) + " " +
           v1::ValueName(names->value(i));
  return out;
}

std::string NumberWithName(std::uint32_t n, const pb::EnumDescriptor* names) {
  std::string name = NumberName(n, names);
  return std::to_string(n) + (name.empty() ? "" : " " + name);
}

const std::vector<OpSpec>& Operations() {
  static const std::vector<OpSpec> kOps = [] {
    std::vector<OpSpec> ops;
    for (const v1::Operation& op : v1::Operations()) ops.push_back(Derive(op));
    return ops;
  }();
  return kOps;
}

const OpSpec* FindOperation(const std::string& name) {
  for (const OpSpec& op : Operations())
    if (op.name == name) return &op;
  return nullptr;
}

std::vector<OptionSpec> OptionSpecs(const OpSpec& op) {
  std::vector<OptionSpec> out;
  for (const OpOption& o : op.options) out.push_back(o.spec);
  return out;
}

v1::Command BuildCommand(const OpSpec& op, const ParsedArgs& args) {
  v1::Command c;
  op.init(&c);
  for (const auto& [name, value] : args.ordered()) {
    auto it = std::find_if(op.options.begin(), op.options.end(),
                           [&](const OpOption& o) { return o.spec.name == name; });
    if (it == op.options.end()) continue;  // a common option of apply/run
    it->set(&c, value);
  }
  op.validate(args, &c);
  return c;
}

v1::Command BuildCommandFromJson(const nlohmann::json& entry, const std::string& where,
                                 const OpSpec** found) {
  if (!entry.is_object())
    throw UsageError(where + ": must be an object such as {\"op\": \"move\", \"nodes\": [3], ...}");
  auto op_it = entry.find("op");
  if (op_it == entry.end() || !op_it->is_string())
    throw UsageError(where + ": needs \"op\" with an operation name (see apply --help)");
  std::string op_name = op_it->get<std::string>();
  std::replace(op_name.begin(), op_name.end(), '_', '-');
  const OpSpec* op = FindOperation(op_name);
  if (!op)
    throw UsageError(where + ": unknown operation \"" + op_it->get<std::string>() +
                     "\" (see skeletonlab apply --help)");
  if (found) *found = op;
  ParsedArgs args;  // what was given, for the checks (flags set to false are not)
  std::vector<std::pair<const OpOption*, std::string>> sets;
  for (auto it = entry.begin(); it != entry.end(); ++it) {
    if (it.key() == "op") continue;
    std::string name = it.key();
    std::replace(name.begin(), name.end(), '_', '-');
    auto opt = std::find_if(op->options.begin(), op->options.end(),
                            [&](const OpOption& o) { return o.spec.name == name; });
    if (opt == op->options.end()) {
      std::string names;
      for (const OpOption& o : op->options) names += (names.empty() ? "" : ", ") + o.spec.name;
      throw UsageError(where + " (" + op->name + "): unknown key \"" + it.key() + "\"" +
                       (names.empty() ? std::string(" (it takes none)") : " (it takes " + names + ")"));
    }
    std::string text = JsonToText(*it, where + " (" + op->name + ") \"" + it.key() + "\"",
                                  opt->spec.value.empty());
    sets.emplace_back(&*opt, text);
    if (text != "false" || !opt->spec.value.empty()) args.Add(name, text);
  }
  try {
    v1::Command c;
    op->init(&c);
    for (const auto& [opt, value] : sets) opt->set(&c, value);
    op->validate(args, &c);
    return c;
  } catch (const UsageError& e) {
    throw UsageError(where + " (" + op->name + "): " + e.what());
  }
}

std::string OperationHelp(const OpSpec& op) {
  std::string out = "usage: skeletonlab apply DOC " + op.name + " [options]\n\n" + op.summary + ".\n";
  if (!op.op->description.empty()) out += "\n" + Wrap(op.op->description, 78) + "\n";
  if (op.long_running)
    out += "Runs with progress on stderr; Ctrl-C cancels it and nothing is committed.\n";
  out += "\noptions:\n";
  out += op.options.empty() ? std::string("  (none)\n") : FormatOptions(OptionSpecs(op));
  out +=
      "\ncommon options:\n"
      "  --expect-revision R  refuse (ABORTED) unless the document is at revision R\n"
      "  --dry-run            compute the effect without committing it\n"
      "  --request-id ID      a retry with the same id returns the first result\n"
      "  --merge-key K        consecutive edits with the same key are one undo step\n";
  return out;
}

std::string OperationList() {
  std::string out;
  std::size_t width = 0;
  for (const OpSpec& op : Operations()) width = std::max(width, op.name.size());
  std::string group;
  for (const OpSpec& op : Operations()) {
    if (op.group != group) {
      group = op.group;
      out += group == "node"     ? "\nnode mode:\n"
             : group == "branch" ? "\nbranch mode:\n"
                                 : "\nskeleton-wide (mesh operations need the document's mesh):\n";
    }
    out += "  " + op.name + std::string(width + 2 - op.name.size(), ' ') + op.summary + "\n";
  }
  return out;
}

}  // namespace skeletonlab::cli
