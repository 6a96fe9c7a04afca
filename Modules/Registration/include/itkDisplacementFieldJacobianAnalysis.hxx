#ifndef itkDisplacementFieldJacobianAnalysis_hxx
#define itkDisplacementFieldJacobianAnalysis_hxx

#include "itkDisplacementFieldJacobianAnalysis.h"

#include "itkImageRegionConstIterator.h"
#include "itkTotalProgressReporter.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>

namespace itk
{

template <typename TDisplacementField, typename TOutputImage>
DisplacementFieldJacobianAnalysis<TDisplacementField, TOutputImage>::DisplacementFieldJacobianAnalysis()
{
  this->AddOptionalInputName("MaskImage");
  this->SetNumberOfRequiredOutputs(2);
  this->SetNthOutput(1, this->MakeOutput(1));
}

template <typename TDisplacementField, typename TOutputImage>
auto
DisplacementFieldJacobianAnalysis<TDisplacementField, TOutputImage>::Determinant(const MatrixType & m) -> RealType
{
  if constexpr (ImageDimension == 2)
  {
    return m(0, 0) * m(1, 1) - m(0, 1) * m(1, 0);
  }
  else
  {
    return m(0, 0) * (m(1, 1) * m(2, 2) - m(1, 2) * m(2, 1)) - m(0, 1) * (m(1, 0) * m(2, 2) - m(1, 2) * m(2, 0)) +
           m(0, 2) * (m(1, 0) * m(2, 1) - m(1, 1) * m(2, 0));
  }
}

template <typename TDisplacementField, typename TOutputImage>
void
DisplacementFieldJacobianAnalysis<TDisplacementField, TOutputImage>::GenerateInputRequestedRegion()
{
  Superclass::GenerateInputRequestedRegion();
  // Every voxel needs its neighbours and the statistics cover the whole field, so read all of it.
  if (auto * field = const_cast<DisplacementFieldType *>(this->GetInput()))
  {
    field->SetRequestedRegionToLargestPossibleRegion();
  }
  if (auto * mask = const_cast<MaskImageType *>(this->GetMaskImage()))
  {
    mask->SetRequestedRegionToLargestPossibleRegion();
  }
}

template <typename TDisplacementField, typename TOutputImage>
void
DisplacementFieldJacobianAnalysis<TDisplacementField, TOutputImage>::EnlargeOutputRequestedRegion(DataObject *)
{
  // A partial output would make the statistics describe only part of the field.
  for (unsigned int i = 0; i < this->GetNumberOfIndexedOutputs(); ++i)
  {
    if (auto * output = this->GetOutput(i))
    {
      output->SetRequestedRegionToLargestPossibleRegion();
    }
  }
}

template <typename TDisplacementField, typename TOutputImage>
void
DisplacementFieldJacobianAnalysis<TDisplacementField, TOutputImage>::AllocateOutputs()
{
  OutputImageType * determinant = this->GetOutput(0);
  determinant->SetBufferedRegion(determinant->GetRequestedRegion());
  determinant->Allocate();
  // The stencil-minimum image costs as much memory as output 0; only allocate it when asked for.
  if (m_GenerateDigitalDiffeomorphismImage)
  {
    OutputImageType * minimum = this->GetOutput(1);
    minimum->SetBufferedRegion(minimum->GetRequestedRegion());
    minimum->Allocate();
  }
}

template <typename TDisplacementField, typename TOutputImage>
void
DisplacementFieldJacobianAnalysis<TDisplacementField, TOutputImage>::BeforeThreadedGenerateData()
{
  const DisplacementFieldType * field = this->GetInput();
  const auto & region = field->GetLargestPossibleRegion();
  if (region.GetNumberOfPixels() == 0)
  {
    itkExceptionMacro(<< "The displacement field is empty.");
  }
  // Neighbours are read through the buffer's offset table, which only spans the buffered region.
  if (field->GetBufferedRegion() != region)
  {
    itkExceptionMacro(<< "The displacement field's buffered region " << field->GetBufferedRegion()
                      << " is not its largest possible region " << region);
  }
  if (const MaskImageType * mask = this->GetMaskImage())
  {
    // The geometry (origin, spacing, direction) is checked by ImageToImageFilter::VerifyInputInformation.
    if (mask->GetLargestPossibleRegion() != region || mask->GetBufferedRegion() != region)
    {
      itkExceptionMacro(<< "The mask's region " << mask->GetBufferedRegion()
                        << " differs from the displacement field's " << region);
    }
  }

  // The threads address the field, the mask and the outputs by one offset.
  for (unsigned int i = 0; i < this->GetNumberOfIndexedOutputs(); ++i)
  {
    const OutputImageType * output = this->GetOutput(i);
    if (output && output->GetBufferPointer() && output->GetBufferedRegion() != region)
    {
      itkExceptionMacro(<< "Output " << i << "'s buffered region " << output->GetBufferedRegion()
                        << " is not the displacement field's region " << region);
    }
  }

  // M = Direction * diag(Spacing) maps index offsets to physical offsets.
  for (unsigned int r = 0; r < ImageDimension; ++r)
  {
    for (unsigned int c = 0; c < ImageDimension; ++c)
    {
      m_IndexToPhysical(r, c) = field->GetDirection()(r, c) * field->GetSpacing()[c];
    }
  }
  m_IndexToPhysicalDeterminant = Determinant(m_IndexToPhysical);
  if (!(std::abs(m_IndexToPhysicalDeterminant) > 0.0))
  {
    itkExceptionMacro(<< "The displacement field's direction times spacing is singular (determinant "
                      << m_IndexToPhysicalDeterminant << ").");
  }

  // Liu et al. 2024, J*_1 and J*_2: the central tetrahedra of the two 5-tetrahedra decompositions.
  m_CentralStencils.clear();
  if constexpr (ImageDimension == 3)
  {
    const std::array<std::array<std::array<int, 3>, 3>, 2> offsets{
      { { { { -1, -1, 0 }, { -1, 0, -1 }, { 0, -1, -1 } } }, { { { 1, 1, 0 }, { 0, 1, 1 }, { 1, 0, 1 } } } }
    };
    for (const auto & stencilOffsets : offsets)
    {
      CentralStencil stencil;
      stencil.Offsets = stencilOffsets;
      for (unsigned int r = 0; r < ImageDimension; ++r)
      {
        for (unsigned int j = 0; j < ImageDimension; ++j)
        {
          RealType sum = 0.0;
          for (unsigned int c = 0; c < ImageDimension; ++c)
          {
            sum += m_IndexToPhysical(r, c) * stencilOffsets[j][c];
          }
          stencil.UndeformedEdges(r, j) = sum;
        }
      }
      stencil.UndeformedDeterminant = Determinant(stencil.UndeformedEdges);
      m_CentralStencils.push_back(stencil);
    }
  }

  m_NumberOfVoxelsInStatistics = 0;
  m_CentralDifferenceFoldedVoxels = 0;
  m_MinimumJacobianDeterminant = NumericTraits<RealType>::max();
  m_MaximumJacobianDeterminant = NumericTraits<RealType>::NonpositiveMin();
  m_DigitalDiffeomorphismFoldedVoxels = 0;
  m_MinimumDigitalDiffeomorphismDeterminant = NumericTraits<RealType>::max();
  m_NonDiffeomorphicVolume = 0.0;
  m_MeanLogJacobian = 0.0;
  m_SDLogJacobian = 0.0;
  m_NonFiniteVoxels = 0;
}

template <typename TDisplacementField, typename TOutputImage>
void
DisplacementFieldJacobianAnalysis<TDisplacementField, TOutputImage>::DynamicThreadedGenerateData(
  const OutputImageRegionType & outputRegionForThread)
{
  const DisplacementFieldType * field = this->GetInput();
  const MaskImageType * mask = this->GetMaskImage();
  OutputImageType * determinantImage = this->GetOutput(0);
  OutputImageType * minimumImage = m_GenerateDigitalDiffeomorphismImage ? this->GetOutput(1) : nullptr;

  const auto & largest = field->GetLargestPossibleRegion();
  const IndexType first = largest.GetIndex();
  const auto size = largest.GetSize();
  const DisplacementVectorType * buffer = field->GetBufferPointer();
  const OffsetValueType * offsetTable = field->GetOffsetTable();
  const RealType detM = m_IndexToPhysicalDeterminant;
  // Undeformed volume (area) of a corner tetrahedron (triangle): |det M| / N!.
  const RealType cornerVolume = std::abs(detM) / (ImageDimension == 3 ? 6.0 : 2.0);

  auto load = [buffer](OffsetValueType offset)
  {
    RealVectorType v;
    for (unsigned int c = 0; c < ImageDimension; ++c)
    {
      v[c] = static_cast<RealType>(buffer[offset][c]);
    }
    return v;
  };

  SizeValueType voxelsInStatistics = 0;
  SizeValueType digitallyFolded = 0;
  SizeValueType nonFinite = 0;
  RealType minimumStencil = NumericTraits<RealType>::max();
  RealType nonDiffeomorphicVolume = 0.0;

  TotalProgressReporter progress(this, determinantImage->GetRequestedRegion().GetNumberOfPixels());

  // Every image here spans the field's largest region (EnlargeOutputRequestedRegion, BeforeThreadedGenerateData), so
  // one offset addresses a voxel in all of them; the region is walked a row (index axis 0) at a time.
  OutputPixelType * const determinants = determinantImage->GetBufferPointer();
  OutputPixelType * const minima = minimumImage ? minimumImage->GetBufferPointer() : nullptr;
  const typename MaskImageType::PixelType * const maskValues = mask ? mask->GetBufferPointer() : nullptr;

  // One voxel. VInterior: every neighbour along every axis exists (no border test, no one-sided difference).
  const auto visit = [&](auto interiorTag, OffsetValueType offset, const IndexType & index)
  {
    constexpr bool VInterior = decltype(interiorTag)::value;
    const bool inStatistics = maskValues ? (maskValues[offset] != 0) : true;
    const RealVectorType u0 = load(offset);

    std::array<bool, ImageDimension> hasPrevious{};
    std::array<bool, ImageDimension> hasNext{};
    std::array<RealVectorType, ImageDimension> forward{};
    std::array<RealVectorType, ImageDimension> backward{};
    bool finite = true;
    for (unsigned int c = 0; c < ImageDimension; ++c)
    {
      finite = finite && std::isfinite(u0[c]);
    }
    for (unsigned int k = 0; k < ImageDimension; ++k)
    {
      hasPrevious[k] = VInterior || index[k] > first[k];
      hasNext[k] = VInterior || index[k] + 1 < first[k] + static_cast<IndexValueType>(size[k]);
      // du along index axis k; phi's difference is the same plus M e_k, added below.
      forward[k] = hasNext[k] ? load(offset + offsetTable[k]) - u0 : RealVectorType(0.0);
      backward[k] = hasPrevious[k] ? u0 - load(offset - offsetTable[k]) : RealVectorType(0.0);
    }

    // Central differences along index axes, one-sided at the borders. det(I + Du M^-1) = det(M + Du) / det(M):
    // the index-space derivative of phi divided by the undeformed cell, which needs no matrix inverse.
    MatrixType dPhi = m_IndexToPhysical;
    for (unsigned int k = 0; k < ImageDimension; ++k)
    {
      const RealVectorType du =
        (hasPrevious[k] && hasNext[k]) ? 0.5 * (forward[k] + backward[k]) : (hasNext[k] ? forward[k] : backward[k]);
      for (unsigned int r = 0; r < ImageDimension; ++r)
      {
        dPhi(r, k) += du[r];
      }
    }
    const RealType centralDeterminant = Determinant(dPhi) / detM;
    determinants[offset] = static_cast<OutputPixelType>(centralDeterminant);

    // Liu et al. 2024, digital diffeomorphism: corner stencils J_{s_1..s_N}; bit k of s set = backward along k.
    RealType stencilMinimum = NumericTraits<RealType>::max();
    RealType voxelNegativeVolume = 0.0;
    for (unsigned int s = 0; s < NumberOfCornerStencils; ++s)
    {
      bool valid = true;
      MatrixType corner = m_IndexToPhysical;
      for (unsigned int k = 0; k < ImageDimension; ++k)
      {
        const bool backwardAlongK = ((s >> k) & 1u) != 0;
        // An axis of length 1 has neither neighbour: the field is taken as constant along it.
        if (!VInterior && size[k] > 1 && !(backwardAlongK ? hasPrevious[k] : hasNext[k]))
        {
          valid = false;
          break;
        }
        const RealVectorType & du = backwardAlongK ? backward[k] : forward[k];
        for (unsigned int r = 0; r < ImageDimension; ++r)
        {
          corner(r, k) += du[r];
        }
      }
      if (!valid)
      {
        continue;
      }
      const RealType det = Determinant(corner) / detM;
      stencilMinimum = std::min(stencilMinimum, det);
      voxelNegativeVolume += std::max(-det, 0.0) * cornerVolume;
    }

    // Liu et al. 2024, J*_1 needs the -1 neighbours along every axis, J*_2 the +1 neighbours.
    for (unsigned int c = 0; c < m_CentralStencils.size(); ++c)
    {
      const CentralStencil & stencil = m_CentralStencils[c];
      const bool valid =
        VInterior || ((c == 0) ? std::all_of(hasPrevious.begin(), hasPrevious.end(), [](bool b) { return b; })
                               : std::all_of(hasNext.begin(), hasNext.end(), [](bool b) { return b; }));
      if (!valid)
      {
        continue;
      }
      MatrixType edges = stencil.UndeformedEdges;
      for (unsigned int j = 0; j < ImageDimension; ++j)
      {
        OffsetValueType neighbour = offset;
        for (unsigned int k = 0; k < ImageDimension; ++k)
        {
          neighbour += stencil.Offsets[j][k] * offsetTable[k];
        }
        const RealVectorType du = load(neighbour) - u0;
        for (unsigned int r = 0; r < ImageDimension; ++r)
        {
          edges(r, j) += du[r];
        }
      }
      const RealType det = Determinant(edges) / stencil.UndeformedDeterminant;
      stencilMinimum = std::min(stencilMinimum, det);
      voxelNegativeVolume += std::max(-det, 0.0) * std::abs(stencil.UndeformedDeterminant) / 6.0;
    }

    if (minima)
    {
      minima[offset] = static_cast<OutputPixelType>(stencilMinimum);
    }
    if (!finite)
    {
      ++nonFinite;
    }
    if (inStatistics)
    {
      ++voxelsInStatistics;
      if (stencilMinimum <= 0.0)
      {
        ++digitallyFolded;
      }
      minimumStencil = std::min(minimumStencil, stencilMinimum);
      // Both decompositions of every cell are tested, so each covers the cell once: half the sum.
      nonDiffeomorphicVolume += 0.5 * voxelNegativeVolume;
    }
  };

  const IndexType regionStart = outputRegionForThread.GetIndex();
  const auto regionSize = outputRegionForThread.GetSize();
  const SizeValueType rowLength = regionSize[0];
  const SizeValueType numberOfRows = rowLength > 0 ? outputRegionForThread.GetNumberOfPixels() / rowLength : 0;
  const IndexValueType firstInterior = first[0] + 1;
  const IndexValueType endInterior = first[0] + static_cast<IndexValueType>(size[0]) - 1;
  for (SizeValueType row = 0; row < numberOfRows; ++row)
  {
    IndexType index = regionStart;
    SizeValueType rest = row;
    bool rowInterior = true;
    for (unsigned int k = 1; k < ImageDimension; ++k)
    {
      index[k] = regionStart[k] + static_cast<IndexValueType>(rest % regionSize[k]);
      rest /= regionSize[k];
      rowInterior =
        rowInterior && index[k] > first[k] && index[k] + 1 < first[k] + static_cast<IndexValueType>(size[k]);
    }
    const OffsetValueType rowOffset = field->ComputeOffset(index);
    for (SizeValueType x = 0; x < rowLength; ++x)
    {
      index[0] = regionStart[0] + static_cast<IndexValueType>(x);
      const OffsetValueType offset = rowOffset + static_cast<OffsetValueType>(x);
      if (rowInterior && index[0] >= firstInterior && index[0] < endInterior)
      {
        visit(std::true_type{}, offset, index);
      }
      else
      {
        visit(std::false_type{}, offset, index);
      }
    }
    progress.Completed(rowLength);
  }

  const std::lock_guard<std::mutex> lock(m_Mutex);
  m_NumberOfVoxelsInStatistics += voxelsInStatistics;
  m_DigitalDiffeomorphismFoldedVoxels += digitallyFolded;
  m_NonFiniteVoxels += nonFinite;
  m_MinimumDigitalDiffeomorphismDeterminant = std::min(m_MinimumDigitalDiffeomorphismDeterminant, minimumStencil);
  m_NonDiffeomorphicVolume += nonDiffeomorphicVolume;
}

template <typename TDisplacementField, typename TOutputImage>
void
DisplacementFieldJacobianAnalysis<TDisplacementField, TOutputImage>::AfterThreadedGenerateData()
{
  if (m_NonFiniteVoxels > 0)
  {
    itkExceptionMacro(<< "The displacement field has non-finite (NaN or infinite) vectors at " << m_NonFiniteVoxels
                      << " voxels.");
  }
  if (m_NumberOfVoxelsInStatistics == 0)
  {
    itkExceptionMacro(<< "The mask selects no voxel of the displacement field.");
  }

  // The central-difference statistics in one serial pass, so that they do not depend on the thread split.
  const OutputImageType * determinantImage = this->GetOutput(0);
  const MaskImageType * mask = this->GetMaskImage();
  const auto & region = determinantImage->GetBufferedRegion();
  ImageRegionConstIterator<MaskImageType> maskIt;
  if (mask)
  {
    maskIt = ImageRegionConstIterator<MaskImageType>(mask, region);
  }
  SizeValueType count = 0;
  RealType mean = 0.0;
  RealType sumOfSquares = 0.0;
  for (ImageRegionConstIterator<OutputImageType> it(determinantImage, region); !it.IsAtEnd(); ++it)
  {
    if (mask)
    {
      const bool inMask = maskIt.Get() != 0;
      ++maskIt;
      if (!inMask)
      {
        continue;
      }
    }
    const auto det = static_cast<RealType>(it.Get());
    if (det <= 0.0)
    {
      ++m_CentralDifferenceFoldedVoxels;
    }
    m_MinimumJacobianDeterminant = std::min(m_MinimumJacobianDeterminant, det);
    m_MaximumJacobianDeterminant = std::max(m_MaximumJacobianDeterminant, det);
    // Learn2Reg's SDlogJ: log of det J clamped to [1e-9, 1e9] (after its optional offset), population SD.
    const RealType logJ =
      std::log(std::clamp(det + m_LogJacobianOffset, LogJacobianClampMinimum, LogJacobianClampMaximum));
    // Welford's update: one pass without the cancellation of sum(x^2) - n mean^2.
    ++count;
    const RealType delta = logJ - mean;
    mean += delta / static_cast<RealType>(count);
    sumOfSquares += delta * (logJ - mean);
  }
  m_MeanLogJacobian = mean;
  m_SDLogJacobian = std::sqrt(sumOfSquares / static_cast<RealType>(count));
}

template <typename TDisplacementField, typename TOutputImage>
void
DisplacementFieldJacobianAnalysis<TDisplacementField, TOutputImage>::PrintSelf(std::ostream & os, Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent << "GenerateDigitalDiffeomorphismImage: " << m_GenerateDigitalDiffeomorphismImage << std::endl;
  os << indent << "LogJacobianOffset: " << m_LogJacobianOffset << std::endl;
  os << indent << "NumberOfVoxelsInStatistics: " << m_NumberOfVoxelsInStatistics << std::endl;
  os << indent << "CentralDifferenceFoldedVoxels: " << m_CentralDifferenceFoldedVoxels << std::endl;
  os << indent << "MinimumJacobianDeterminant: " << m_MinimumJacobianDeterminant << std::endl;
  os << indent << "MaximumJacobianDeterminant: " << m_MaximumJacobianDeterminant << std::endl;
  os << indent << "DigitalDiffeomorphismFoldedVoxels: " << m_DigitalDiffeomorphismFoldedVoxels << std::endl;
  os << indent << "MinimumDigitalDiffeomorphismDeterminant: " << m_MinimumDigitalDiffeomorphismDeterminant << std::endl;
  os << indent << "NonDiffeomorphicVolume: " << m_NonDiffeomorphicVolume << std::endl;
  os << indent << "MeanLogJacobian: " << m_MeanLogJacobian << std::endl;
  os << indent << "SDLogJacobian: " << m_SDLogJacobian << std::endl;
  os << indent << "IndexToPhysical: " << m_IndexToPhysical << std::endl;
  os << indent << "NumberOfCentralStencils: " << m_CentralStencils.size() << std::endl;
}

} // namespace itk

#endif
