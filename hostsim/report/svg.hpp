#pragma once
// A small SVG writer for the plots of a simulated run.
//
// It knows only SVG user units (x to the right, y downwards); the mapping from
// the navigation frame (X north, Y east, metres; north drawn up) belongs to the
// plots (plots.hpp). Every number goes through format_fixed, so a document
// does not depend on the process's or the stream's locale, and the same calls
// give byte-identical text. A non-finite number is refused with an exception
// rather than written as "nan" or "inf", which no SVG reader accepts.
#include <filesystem>
#include <functional>
#include <iosfwd>
#include <string>
#include <string_view>
#include <vector>

namespace ugv::hostsim::report {

// `value` with exactly `decimals` digits after a '.', whatever the locale;
// a value that rounds to zero is written without a sign ("0.00", never
// "-0.00"). Throws std::invalid_argument for NaN or ±inf.
std::string format_fixed(double value, int decimals);

// Text safe inside an element or a double-quoted attribute: & < > " ' escaped.
std::string xml_escape(std::string_view text);

struct Attr {
  std::string name;
  std::string value;  // raw text; escaped when written
};
using Attrs = std::vector<Attr>;

struct SvgPoint {
  double x;
  double y;
};

class SvgDocument {
 public:
  // A document of width × height user units with viewBox "0 0 width height";
  // coordinates are written with `decimals` digits.
  SvgDocument(double width, double height, int decimals = 2);

  // A number formatted as this document writes coordinates.
  std::string num(double value) const { return format_fixed(value, decimals_); }

  void begin_group(const Attrs& attrs = {});
  void end_group();

  // Throws std::invalid_argument for fewer than two points: one would draw nothing.
  void polyline(const std::vector<SvgPoint>& points, const Attrs& attrs = {});
  void line(SvgPoint a, SvgPoint b, const Attrs& attrs = {});
  void circle(SvgPoint centre, double r, const Attrs& attrs = {});
  void rect(double x, double y, double width, double height, const Attrs& attrs = {});
  void text(SvgPoint at, std::string_view content, const Attrs& attrs = {});

  // The whole document. Throws std::logic_error if a group is still open, so
  // an unbalanced document is never produced.
  std::string str() const;
  void write(std::ostream& out) const;

 private:
  void open_tag(std::string_view name, const Attrs& geometry, const Attrs& attrs, bool self_closing);

  double width_;
  double height_;
  int decimals_;
  int open_groups_ = 0;
  std::string body_;
};

// Writes what `write` produces to `path`, replacing the file. The text is
// produced completely before the file is opened, so an exception from `write`
// leaves no half-written file. Throws std::runtime_error naming the path when
// the file cannot be opened or written.
void write_svg_file(const std::filesystem::path& path, const std::function<void(std::ostream&)>& write);

}  // namespace ugv::hostsim::report
