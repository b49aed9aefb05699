#pragma once
/// \file scene_table.hpp
/// One TOML table of a scene being read, strictly: typed getters that throw SceneError
/// naming the file, the line and the dotted key, and finish(), which refuses any key no
/// reader asked for. The scene reader (scene.cpp) and the solid back-ends' settings
/// readers (solid_settings.hpp) read through it.
#include <array>
#include <cmath>
#include <functional>
#include <optional>
#include <set>
#include <string>
#include <toml++/toml.h>
#include <vector>

#include "expression.hpp"
#include "scene.hpp"

namespace fsiv {

namespace scene_detail {

inline std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (size_t k = 0; k < v.size(); ++k) s += (k ? ", " : "") + v[k];
  return s;
}

inline long line_of(const toml::node* n) { return n ? static_cast<long>(n->source().begin.line) : 0; }

/// One TOML table being read: remembers which keys were asked for, so that anything
/// left over is reported as unknown.
}  // namespace scene_detail

/// A table of the scene: remembers which keys were asked for, so that anything left over
/// is reported.
class SceneTable {
 public:
  SceneTable(const toml::table& table, std::string path, const std::string& file)
      : table_(table), path_(std::move(path)), file_(file) {}

  std::string key(const std::string& k) const { return path_.empty() ? k : path_ + "." + k; }

  [[noreturn]] void fail(const std::string& k, const std::string& what) const {
    const toml::node* n = table_.get(k);
    throw SceneError(file_, n ? scene_detail::line_of(n) : scene_detail::line_of(&table_), key(k), what);
  }

  const toml::node* get(const std::string& k) {
    seen_.insert(k);
    return table_.get(k);
  }
  bool has(const std::string& k) const { return table_.contains(k); }

  const toml::node& require(const std::string& k) {
    const toml::node* n = get(k);
    if (!n) {
      long line = scene_detail::line_of(&table_);
      throw SceneError(file_, line > 0 ? line : 1, key(k), "required key is missing");
    }
    return *n;
  }

  double number(const toml::node& n, const std::string& k) const {
    if (auto d = n.value_exact<double>()) {
      if (!std::isfinite(*d)) fail(k, "must be a finite number, got " + std::to_string(*d));
      return *d;
    }
    if (auto i = n.value_exact<int64_t>()) return static_cast<double>(*i);
    fail(k, std::string("expected a number, got ") + type_name(n));
  }
  double number(const std::string& k) { return number(require(k), k); }
  double number(const std::string& k, double fallback) {
    const toml::node* n = get(k);
    return n ? number(*n, k) : fallback;
  }
  std::optional<double> optional_number(const std::string& k) {
    const toml::node* n = get(k);
    if (!n) return std::nullopt;
    return number(*n, k);
  }
  long integer(const std::string& k, std::optional<long> fallback = std::nullopt) {
    const toml::node* n = fallback ? get(k) : &require(k);
    if (!n) return *fallback;
    if (auto i = n->value_exact<int64_t>()) return static_cast<long>(*i);
    fail(k, std::string("expected an integer, got ") + type_name(*n));
  }
  bool boolean(const std::string& k, bool fallback) {
    const toml::node* n = get(k);
    if (!n) return fallback;
    if (auto b = n->value_exact<bool>()) return *b;
    fail(k, std::string("expected true or false, got ") + type_name(*n));
  }
  std::string string(const std::string& k, std::optional<std::string> fallback = std::nullopt) {
    const toml::node* n = fallback ? get(k) : &require(k);
    if (!n) return *fallback;
    if (auto s = n->value_exact<std::string>()) return *s;
    fail(k, std::string("expected a string, got ") + type_name(*n));
  }
  std::string choice(const std::string& k, const std::vector<std::string>& allowed,
                     std::optional<std::string> fallback = std::nullopt) {
    std::string s = string(k, fallback);
    for (const auto& a : allowed)
      if (a == s) return s;
    fail(k, "unknown value '" + s + "'; valid: " + scene_detail::join(allowed));
  }
  Expression expression(const std::string& k, std::optional<std::string> fallback = std::nullopt) {
    std::string text = string(k, fallback);
    try {
      return Expression(text);
    } catch (const std::invalid_argument& e) {
      fail(k, e.what());
    }
  }
  std::array<double, 2> pair(const std::string& k) {
    const toml::node& n = require(k);
    const toml::array* a = n.as_array();
    if (!a || a->size() != 2) fail(k, "expected an array of two numbers");
    return {number((*a)[0], k), number((*a)[1], k)};
  }
  std::array<Expression, 2> expression_pair(const std::string& k) {
    const toml::node& n = require(k);
    const toml::array* a = n.as_array();
    if (!a || a->size() != 2 || !(*a)[0].is_string() || !(*a)[1].is_string())
      fail(k, "expected an array of two expression strings");
    try {
      return {Expression(*(*a)[0].value<std::string>()), Expression(*(*a)[1].value<std::string>())};
    } catch (const std::invalid_argument& e) {
      fail(k, e.what());
    }
  }
  std::vector<std::array<double, 2>> pair_list(const std::string& k) {
    const toml::node& n = require(k);
    const toml::array* a = n.as_array();
    if (!a) fail(k, "expected an array of [x, y] pairs");
    std::vector<std::array<double, 2>> out;
    for (const auto& item : *a) {
      const toml::array* p = item.as_array();
      if (!p || p->size() != 2) fail(k, "expected an array of [x, y] pairs");
      out.push_back({number((*p)[0], k), number((*p)[1], k)});
    }
    return out;
  }
  SceneTable table(const std::string& k, bool required) {
    const toml::node* n = required ? &require(k) : get(k);
    static const toml::table empty;
    if (!n) return SceneTable(empty, key(k), file_);
    if (!n->is_table()) fail(k, std::string("expected a table, got ") + type_name(*n));
    return SceneTable(*n->as_table(), key(k), file_);
  }
  std::vector<SceneTable> table_array(const std::string& k, bool required) {
    const toml::node* n = required ? &require(k) : get(k);
    std::vector<SceneTable> out;
    if (!n) return out;
    const toml::array* a = n->as_array();
    if (!a) fail(k, "expected an array of tables ([[" + key(k) + "]])");
    for (size_t i = 0; i < a->size(); ++i) {
      if (!(*a)[i].is_table()) fail(k, "expected an array of tables ([[" + key(k) + "]])");
      out.emplace_back(*(*a)[i].as_table(), key(k) + "." + std::to_string(i), file_);
    }
    return out;
  }
  /// Throws for the first key that no reader asked for: "unknown key", or what `explain`
  /// says of it when it knows the key (another reader's, say).
  void finish(const std::function<std::string(const std::string& key)>& explain = {}) const {
    for (auto&& [k, v] : table_) {
      std::string name(k.str());
      if (!seen_.count(name)) {
        long line = static_cast<long>(k.source().begin.line);
        std::string why = explain ? explain(name) : std::string();
        throw SceneError(file_, line > 0 ? line : scene_detail::line_of(&v), key(name), why.empty() ? "unknown key" : why);
      }
    }
  }
  /// The keys asked for so far (a reader run on an empty table lists the keys it reads).
  const std::set<std::string>& asked() const { return seen_; }
  /// The dotted path of this table ("solid.bodies.0").
  const std::string& path() const { return path_; }

  static const char* type_name(const toml::node& n) {
    switch (n.type()) {
      case toml::node_type::string: return "a string";
      case toml::node_type::integer: return "an integer";
      case toml::node_type::floating_point: return "a float";
      case toml::node_type::boolean: return "a boolean";
      case toml::node_type::array: return "an array";
      case toml::node_type::table: return "a table";
      default: return "a date or time";
    }
  }

 private:
  const toml::table& table_;
  std::string path_;
  const std::string& file_;
  std::set<std::string> seen_;
};

}  // namespace fsiv
