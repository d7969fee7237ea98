#pragma once

#include <map>
#include <string>

namespace shipauto::idl {

// Type name ("shipauto::OwnShipState") -> the IDL text it was generated from.
const std::map<std::string, std::string>& idl_texts();

}  // namespace shipauto::idl
