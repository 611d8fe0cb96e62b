#include "anisometric/adapt/io/vtk_output.hpp"

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDoubleArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridWriter.h>

#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

#include "anisometric/adapt/io/atomic_file.hpp"

namespace anisometric {

namespace {
vtkNew<vtkDoubleArray> make_array(const DataArray& a, std::size_t count, const char* where) {
  if (a.values.size() != count * static_cast<std::size_t>(a.components))
    throw std::invalid_argument(fmt::format("vtu {} array '{}': {} values for {} entries x {} components", where,
                                            a.name, a.values.size(), count, a.components));
  vtkNew<vtkDoubleArray> arr;
  arr->SetName(a.name.c_str());
  arr->SetNumberOfComponents(a.components);
  arr->SetNumberOfTuples(static_cast<vtkIdType>(count));
  for (std::size_t i = 0; i < a.component_names.size() && i < static_cast<std::size_t>(a.components); ++i)
    arr->SetComponentName(static_cast<vtkIdType>(i), a.component_names[i].c_str());
  std::copy(a.values.begin(), a.values.end(), arr->GetPointer(0));
  return arr;
}
}  // namespace

void write_vtu(const std::filesystem::path& path, const TriangleMesh& mesh, const std::vector<DataArray>& point_data,
               const std::vector<DataArray>& cell_data) {
  vtkNew<vtkUnstructuredGrid> grid;
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(static_cast<vtkIdType>(mesh.num_vertices()));
  for (std::size_t i = 0; i < mesh.num_vertices(); ++i)
    points->SetPoint(static_cast<vtkIdType>(i), mesh.vertices[i].x, mesh.vertices[i].y, 0.0);
  grid->SetPoints(points);
  grid->Allocate(static_cast<vtkIdType>(mesh.num_triangles()));
  for (const auto& t : mesh.triangles) {
    const vtkIdType ids[3] = {t[0], t[1], t[2]};
    grid->InsertNextCell(VTK_TRIANGLE, 3, ids);
  }
  for (const DataArray& a : point_data) {
    auto arr = make_array(a, mesh.num_vertices(), "point");
    grid->GetPointData()->AddArray(arr);
    if (a.components == 1 && !grid->GetPointData()->GetScalars()) grid->GetPointData()->SetScalars(arr);
    if (a.components == 9 && !grid->GetPointData()->GetTensors()) grid->GetPointData()->SetTensors(arr);
  }
  for (const DataArray& a : cell_data) grid->GetCellData()->AddArray(make_array(a, mesh.num_triangles(), "cell"));
  write_atomically(path, [&](const std::filesystem::path& temp) {
    vtkNew<vtkXMLUnstructuredGridWriter> writer;
    writer->SetFileName(temp.c_str());
    writer->SetInputData(grid);
    writer->SetDataModeToAppended();
    writer->EncodeAppendedDataOff();
    writer->SetCompressorTypeToZLib();
    if (writer->Write() != 1) throw std::runtime_error(fmt::format("VTK could not write '{}'", path.string()));
  });
}

void write_pvd(const std::filesystem::path& path, const std::vector<PvdEntry>& entries) {
  std::ostringstream s;
  s << "<?xml version=\"1.0\"?>\n"
       "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n  <Collection>\n";
  for (const PvdEntry& e : entries)
    s << fmt::format("    <DataSet timestep=\"{}\" group=\"\" part=\"0\" file=\"{}\"/>\n", e.time, e.file);
  s << "  </Collection>\n</VTKFile>\n";
  write_text_atomically(path, s.str());
}

}  // namespace anisometric
