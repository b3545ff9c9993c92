// Numbers as text, in the two forms the project writes them: exact, for
// files and for messages that echo a value back (the shortest text that
// reads back as the same double), and fixed, for tables and summaries a
// person reads.
#pragma once

#include <string>

namespace deconflict {

// Shortest text that reads back as exactly x ("-1", "0.1", "40", "1e+300";
// "nan", "inf", "-inf" for the values that are not finite).
std::string format_number(double x);

// x with `digits` decimals ("3.142" for digits 3).
std::string fixed(double x, int digits = 3);

}  // namespace deconflict
