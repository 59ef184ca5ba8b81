#pragma once
/// @file
/// One error convention for every slipnav module:
///  - API misuse (an argument outside its domain, e.g. a negative resolution): std::invalid_argument,
///    whose message names the parameter and the value;
///  - bad files and data (what a reader or parser is given): DataError, whose message names the file
///    (or the source), the field and the value;
///  - states a model cannot evaluate are not errors: they are statuses (slip::Status,
///    traversability::Rejection), and every planner and costmap treats them as unsafe.

#include <stdexcept>
#include <string>

namespace slipnav {

/// A file or a piece of data that cannot be used: missing, truncated, malformed, out of range.
/// The message reads "<file or source>: <field>: <value and what is wrong>".
class DataError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace slipnav
