// The SVG writer: numbers through std::to_chars (locale-independent by the
// standard's definition), text escaped, groups counted so the document that
// comes out is always balanced.
#include "hostsim/report/svg.hpp"

#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <initializer_list>
#include <ostream>
#include <sstream>
#include <stdexcept>

namespace ugv::hostsim::report {

std::string format_fixed(double value, int decimals) {
  if (!std::isfinite(value)) {
    throw std::invalid_argument("SVG number is not finite (NaN or infinity); refusing to write it");
  }
  if (decimals < 0 || decimals > 12) {
    throw std::invalid_argument("SVG number: decimals must be 0..12, got " + std::to_string(decimals));
  }
  // The longest fixed form of a finite double is 309 integer digits, a sign,
  // a point and the decimals.
  std::array<char, 340> buf{};
  const auto [end, ec] = std::to_chars(buf.data(), buf.data() + buf.size(), value, std::chars_format::fixed, decimals);
  if (ec != std::errc{}) throw std::invalid_argument("SVG number: cannot format value");
  std::string s(buf.data(), end);
  // -0.001 rounds to "-0.00": drop the sign so equal pictures give equal text.
  if (!s.empty() && s[0] == '-' && s.find_first_not_of("-0.") == std::string::npos) s.erase(0, 1);
  return s;
}

std::string xml_escape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += c;
    }
  }
  return out;
}

SvgDocument::SvgDocument(double width, double height, int decimals)
    : width_(width), height_(height), decimals_(decimals) {
  if (!(width > 0.0) || !(height > 0.0) || !std::isfinite(width) || !std::isfinite(height)) {
    throw std::invalid_argument("SVG document: width and height must be finite and > 0");
  }
  (void)format_fixed(0.0, decimals);  // validates `decimals` now rather than at the first number
}

void SvgDocument::open_tag(std::string_view name, const Attrs& geometry, const Attrs& attrs, bool self_closing) {
  body_ += '<';
  body_ += name;
  for (const Attrs* list : {&geometry, &attrs}) {
    for (const Attr& a : *list) {
      body_ += ' ';
      body_ += a.name;
      body_ += "=\"";
      body_ += xml_escape(a.value);
      body_ += '"';
    }
  }
  body_ += self_closing ? "/>\n" : ">";
}

void SvgDocument::begin_group(const Attrs& attrs) {
  open_tag("g", {}, attrs, false);
  body_ += '\n';
  ++open_groups_;
}

void SvgDocument::end_group() {
  if (open_groups_ == 0) throw std::logic_error("SVG document: end_group without begin_group");
  --open_groups_;
  body_ += "</g>\n";
}

void SvgDocument::polyline(const std::vector<SvgPoint>& points, const Attrs& attrs) {
  if (points.size() < 2) throw std::invalid_argument("SVG polyline needs at least two points");
  // Spaces only between numbers: a comma separator would read as a decimal
  // point to a human in many locales.
  std::string coords;
  coords.reserve(points.size() * 16);
  for (const SvgPoint& p : points) {
    if (!coords.empty()) coords += ' ';
    coords += num(p.x);
    coords += ' ';
    coords += num(p.y);
  }
  open_tag("polyline", {{"points", coords}}, attrs, true);
}

void SvgDocument::line(SvgPoint a, SvgPoint b, const Attrs& attrs) {
  open_tag("line", {{"x1", num(a.x)}, {"y1", num(a.y)}, {"x2", num(b.x)}, {"y2", num(b.y)}}, attrs, true);
}

void SvgDocument::circle(SvgPoint centre, double r, const Attrs& attrs) {
  if (!(r >= 0.0)) throw std::invalid_argument("SVG circle radius must be >= 0");
  open_tag("circle", {{"cx", num(centre.x)}, {"cy", num(centre.y)}, {"r", num(r)}}, attrs, true);
}

void SvgDocument::rect(double x, double y, double width, double height, const Attrs& attrs) {
  if (!(width >= 0.0) || !(height >= 0.0)) throw std::invalid_argument("SVG rect size must be >= 0");
  open_tag("rect", {{"x", num(x)}, {"y", num(y)}, {"width", num(width)}, {"height", num(height)}}, attrs, true);
}

void SvgDocument::text(SvgPoint at, std::string_view content, const Attrs& attrs) {
  open_tag("text", {{"x", num(at.x)}, {"y", num(at.y)}}, attrs, false);
  body_ += xml_escape(content);
  body_ += "</text>\n";
}

std::string SvgDocument::str() const {
  if (open_groups_ != 0) {
    throw std::logic_error("SVG document: " + std::to_string(open_groups_) + " group(s) still open");
  }
  const std::string w = num(width_);
  const std::string h = num(height_);
  std::string out;
  out.reserve(body_.size() + 256);
  out += "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  out += "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + w + "\" height=\"" + h + "\" viewBox=\"0 0 " + w + " " +
         h + "\" font-family=\"sans-serif\" font-size=\"12\">\n";
  out += body_;
  out += "</svg>\n";
  return out;
}

void SvgDocument::write(std::ostream& out) const { out << str(); }

void write_svg_file(const std::filesystem::path& path, const std::function<void(std::ostream&)>& write) {
  std::ostringstream text;
  write(text);
  const std::string content = text.str();
  errno = 0;
  std::ofstream file(path, std::ios::binary | std::ios::trunc);
  if (!file) {
    const int err = errno;
    throw std::runtime_error("cannot open SVG file " + path.string() + " for writing" +
                             (err != 0 ? std::string(": ") + std::strerror(err) : std::string()));
  }
  file.write(content.data(), static_cast<std::streamsize>(content.size()));
  file.close();
  if (!file) throw std::runtime_error("cannot write SVG file " + path.string() + " (disk full or I/O error?)");
}

}  // namespace ugv::hostsim::report
