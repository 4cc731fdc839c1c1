#include "io/vtk_writer.hpp"

#include <vtkCellArray.h>
#include <vtkDoubleArray.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkTypeInt64Array.h>
#include <vtkUnsignedCharArray.h>
#include <vtkXMLPolyDataWriter.h>

#include <fmt/format.h>

#include "io/atomic_file.hpp"

namespace cf {
namespace {

// Writes `width` components per particle, the field's own followed by zeros.
template <class Array, class T>
void add_array(vtkPolyData* poly, const FieldDecl& d, const T* data, std::size_t n, int width) {
  vtkNew<Array> arr;
  arr->SetName(d.name.c_str());
  arr->SetNumberOfComponents(width);
  arr->SetNumberOfTuples(static_cast<vtkIdType>(n));
  for (std::size_t i = 0; i < n; ++i)
    for (int c = 0; c < width; ++c)
      arr->SetValue(static_cast<vtkIdType>(i * width + c), c < d.components ? data[i * d.components + c] : T(0));
  poly->GetPointData()->AddArray(arr);
}

}  // namespace

void write_vtp(const std::string& path, const ParticleStore& store, int dim) {
  const std::size_t n = store.size();
  vtkNew<vtkPolyData> poly;
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(static_cast<vtkIdType>(n));
  const double* x = store.f64("position");
  vtkNew<vtkCellArray> verts;
  for (std::size_t i = 0; i < n; ++i) {
    double p[3] = {x[i * dim], x[i * dim + 1], dim == 3 ? x[i * dim + 2] : 0.0};
    points->SetPoint(static_cast<vtkIdType>(i), p);
    vtkIdType id = static_cast<vtkIdType>(i);
    verts->InsertNextCell(1, &id);
  }
  poly->SetPoints(points);
  poly->SetVerts(verts);
  for (const auto& d : store.fields()) {
    if (!d.output || d.name == "position") continue;
    // ParaView's Glyph and Stream Tracer filters take 3-component vectors: a 2D run's vectors get z = 0.
    const int width = dim == 2 && d.components == 2 ? 3 : d.components;
    switch (d.type) {
      case FieldType::f64: add_array<vtkDoubleArray>(poly, d, static_cast<const double*>(store.raw(d.name)), n, width); break;
      case FieldType::i64: add_array<vtkTypeInt64Array>(poly, d, static_cast<const std::int64_t*>(store.raw(d.name)), n, width); break;
      case FieldType::i32: add_array<vtkIntArray>(poly, d, static_cast<const std::int32_t*>(store.raw(d.name)), n, width); break;
      case FieldType::u8: add_array<vtkUnsignedCharArray>(poly, d, static_cast<const std::uint8_t*>(store.raw(d.name)), n, width); break;
    }
  }
  produce_file_atomic(path, [&](const std::string& tmp) {
    vtkNew<vtkXMLPolyDataWriter> writer;
    writer->SetFileName(tmp.c_str());
    writer->SetInputData(poly);
    writer->SetDataModeToAppended();
    writer->EncodeAppendedDataOff();
    if (writer->Write() != 1) throw std::runtime_error("VTK could not write " + tmp);
  });
}

VtkSeries::VtkSeries(std::string dir, std::string stem, int dim) : dir_(std::move(dir)), stem_(std::move(stem)), dim_(dim) {}

std::string VtkSeries::write(const ParticleStore& store, double time) {
  std::string name = fmt::format("{}_{:05d}.vtp", stem_, entries_.size());
  write_vtp(dir_ + "/" + name, store, dim_);
  entries_.emplace_back(time, name);
  write_index();
  return name;
}

void VtkSeries::write_index() const {
  std::string xml = "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n  <Collection>\n";
  for (const auto& [t, f] : entries_) xml += fmt::format("    <DataSet timestep=\"{:.9g}\" part=\"0\" file=\"{}\"/>\n", t, f);
  xml += "  </Collection>\n</VTKFile>\n";
  write_file_atomic(dir_ + "/" + stem_ + ".pvd", xml);
}

}  // namespace cf
