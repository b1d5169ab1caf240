// The VTK side of sim/io/vtk_export.h, built as the module vwc_vtk_io (scenes/module.h): VTK's XML
// PolyData writer and reader. Errors come back as text, never as VTK's console output.
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkNew.h>
#include <vtkObject.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkUnsignedCharArray.h>
#include <vtkUnsignedShortArray.h>
#include <vtkXMLPolyDataReader.h>
#include <vtkXMLPolyDataWriter.h>

#include <string>

#include "sim/io/vtk_export.h"

namespace {

thread_local std::string error;  // the last call's reason, returned as a C string

const char* Result(std::string text) {
  error = std::move(text);
  return error.c_str();
}

// A named per-point or per-cell byte array.
vtkNew<vtkUnsignedCharArray> Bytes(const char* name, const std::uint8_t* data, std::size_t n) {
  vtkNew<vtkUnsignedCharArray> a;
  a->SetName(name);
  a->SetNumberOfValues(static_cast<vtkIdType>(n));
  for (std::size_t i = 0; i < n; ++i) a->SetValue(static_cast<vtkIdType>(i), data[i]);
  return a;
}

const char* Write(const char* path, vtkPolyData* data) {
  vtkObject::GlobalWarningDisplayOff();  // our message, not VTK's console log
  vtkNew<vtkXMLPolyDataWriter> writer;
  writer->SetFileName(path);
  writer->SetInputData(data);
  writer->SetDataModeToAppended();
  writer->SetCompressorTypeToZLib();
  return writer->Write() == 1 ? Result("") : Result("VTK could not write the file");
}

}  // namespace

extern "C" {

const char* vwc_write_cloud_vtp(const char* path, const float* xyz, std::size_t n,
                                const std::uint8_t* labels, const std::uint8_t* truth) {
  // the points, one vertex cell each, and their labels
  vtkNew<vtkPoints> points;
  points->SetDataTypeToFloat();
  points->SetNumberOfPoints(static_cast<vtkIdType>(n));
  vtkNew<vtkCellArray> vertices;
  for (std::size_t i = 0; i < n; ++i) {
    points->SetPoint(static_cast<vtkIdType>(i), xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);
    const vtkIdType id = static_cast<vtkIdType>(i);
    vertices->InsertNextCell(1, &id);
  }
  vtkNew<vtkPolyData> data;
  data->SetPoints(points);
  data->SetVerts(vertices);
  data->GetPointData()->AddArray(Bytes("label", labels, n));
  if (truth != nullptr) data->GetPointData()->AddArray(Bytes("truth", truth, n));
  data->GetPointData()->SetActiveScalars("label");
  return Write(path, data);
}

const char* vwc_read_cloud_vtp(const char* path, vwc::sim::VtkCloud* out) {
  vtkObject::GlobalWarningDisplayOff();
  vtkNew<vtkXMLPolyDataReader> reader;
  if (reader->CanReadFile(path) == 0) return Result("not a VTK XML PolyData file");
  reader->SetFileName(path);
  reader->Update();
  vtkPolyData* data = reader->GetOutput();
  auto* labels = vtkUnsignedCharArray::SafeDownCast(data->GetPointData()->GetArray("label"));
  auto* truth = vtkUnsignedCharArray::SafeDownCast(data->GetPointData()->GetArray("truth"));
  const vtkIdType n = data->GetNumberOfPoints();
  if (labels == nullptr || labels->GetNumberOfValues() != n)
    return Result("no byte array \"label\" with one value per point");
  for (vtkIdType i = 0; i < n; ++i) {
    double p[3];
    data->GetPoint(i, p);
    out->points_world.emplace_back(static_cast<float>(p[0]), static_cast<float>(p[1]),
                                   static_cast<float>(p[2]));
    out->labels.push_back(labels->GetValue(i));
    if (truth != nullptr && truth->GetNumberOfValues() == n)
      out->truth.push_back(truth->GetValue(i));
  }
  return Result("");
}

const char* vwc_write_mesh_vtp(const char* path, const float* xyz, std::size_t vertices,
                               const int* triangles, std::size_t count,
                               const std::uint16_t* object_id, const std::uint8_t* semantic) {
  vtkNew<vtkPoints> points;
  points->SetDataTypeToFloat();
  points->SetNumberOfPoints(static_cast<vtkIdType>(vertices));
  for (std::size_t i = 0; i < vertices; ++i)
    points->SetPoint(static_cast<vtkIdType>(i), xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);
  vtkNew<vtkCellArray> polys;
  vtkNew<vtkUnsignedShortArray> ids;
  ids->SetName("object_id");
  for (std::size_t t = 0; t < count; ++t) {
    const vtkIdType tri[3] = {triangles[3 * t], triangles[3 * t + 1], triangles[3 * t + 2]};
    polys->InsertNextCell(3, tri);
    ids->InsertNextValue(object_id[t]);
  }
  vtkNew<vtkPolyData> data;
  data->SetPoints(points);
  data->SetPolys(polys);
  data->GetCellData()->AddArray(ids);
  data->GetCellData()->AddArray(Bytes("semantic", semantic, count));
  return Write(path, data);
}

}  // extern "C"
